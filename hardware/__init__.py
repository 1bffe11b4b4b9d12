"""The real chair: wire protocol, serial source, raw logs and replay, ESP32 firmware.

Imports numpy, pyserial, cobs and :mod:`odometry` only; never mujoco, gymnasium or rerun.
"""
