# A downstream project using an installed swashplate: the whole recipe is
# find_package + target_link_libraries. Build it against an install prefix:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.25)
project(swashplate_consumer LANGUAGES CXX)

find_package(swashplate REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE swashplate::swashplate)
