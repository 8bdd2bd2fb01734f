cmake_minimum_required(VERSION 3.22)
project(quartic_saddle LANGUAGES CXX)

find_package(escape 0.1 CONFIG REQUIRED)

# quartic_saddle.so: load it with `escape --plugin <build dir>/quartic_saddle.so <command>`.
escape_add_model(quartic_saddle quartic_saddle.cpp)
