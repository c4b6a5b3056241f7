# A game project that uses an installed Tangent through find_package, as a user's would.
cmake_minimum_required(VERSION 3.25)
project(TangentConsumer LANGUAGES C CXX)
find_package(Tangent 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE Tangent::engine)
