# An outside project that uses the installed biped7 package, exactly as a user would.
cmake_minimum_required(VERSION 3.22)
project(biped7_consumer LANGUAGES CXX)
find_package(biped7 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE biped7::biped7)
