cmake_minimum_required(VERSION 3.16)
project(hifes_consumer_fetch_content LANGUAGES CXX)
include(FetchContent)
FetchContent_Declare(hifes SOURCE_DIR ${HIFES_SOURCE_DIR})  # a local path: no network
FetchContent_MakeAvailable(hifes)
add_executable(consumer ../consumer.cpp)
target_link_libraries(consumer PRIVATE hifes::hifes)
