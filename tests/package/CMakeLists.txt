# A project of a user's own, built against an *installed* flexarm.
cmake_minimum_required(VERSION 3.21)
project(flexarm_consumer LANGUAGES CXX)
find_package(flexarm 0.1 CONFIG REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE flexarm::flexarm flexarm::config)
