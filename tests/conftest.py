import os

# mujoco reads MUJOCO_GL when it is first imported, and headless rendering here needs EGL.
os.environ.setdefault("MUJOCO_GL", "egl")
