# A project outside lookout that finds the installed package and links lookout::hogcore.
cmake_minimum_required(VERSION 3.25)
project(lookout_consumer CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(lookout REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE lookout::hogcore)
