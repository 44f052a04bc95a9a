# A project of a user's that links the installed adrc-hil libraries (tests/install/test_install.sh).
cmake_minimum_required(VERSION 3.22)
project(adrc_hil_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(adrc_hil 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE adrc_hil::control adrc_hil::can_codec)
target_compile_options(consumer PRIVATE -Wall -Wextra -Werror)
