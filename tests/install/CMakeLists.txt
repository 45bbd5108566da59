# A program outside gransph's tree that finds the installed package and links gransph::core
# alone (the regression test install_find_package configures and builds it against a
# temporary prefix). COMPONENTS core: only Eigen3, nanoflann and OpenMP are looked for.
cmake_minimum_required(VERSION 3.25)
project(gransph_install_check LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(gransph REQUIRED COMPONENTS core)

add_executable(anand_gu_step main.cpp)
target_link_libraries(anand_gu_step PRIVATE gransph::core)
