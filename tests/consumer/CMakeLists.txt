# A project of a user's own, built against an installed mesocontact (tests/CMakeLists.txt runs it).
cmake_minimum_required(VERSION 3.25)
project(mesocontact_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(mesocontact 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE mesocontact::collision mesocontact::analytics mesocontact::bulk)
