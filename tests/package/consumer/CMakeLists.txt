# A project outside v2vlp that finds the installed package and links v2vlp::localization.
cmake_minimum_required(VERSION 3.20)
project(v2vlp_consumer LANGUAGES CXX)
find_package(v2vlp 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE v2vlp::localization)
