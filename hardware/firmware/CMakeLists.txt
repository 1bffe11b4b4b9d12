# ESP-IDF v5.x project of the wheelchair encoder bridge (ESP32 with PCNT; not the ESP32-C3).
cmake_minimum_required(VERSION 3.16)
include($ENV{IDF_PATH}/tools/cmake/project.cmake)
project(wheelchair_encoder_bridge)
