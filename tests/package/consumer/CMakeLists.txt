# A project outside FlapIR using its installed CMake package: one program links the optimiser
# alone (flapir::opt), one the solver core alone (flapir::physics).
cmake_minimum_required(VERSION 3.18)
project(flapir_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(flapir 0.1 REQUIRED)
message(STATUS "found flapir ${flapir_VERSION} in ${flapir_DIR}")

add_executable(optimise_sphere optimise_sphere.cpp)
target_link_libraries(optimise_sphere PRIVATE flapir::opt)
add_executable(flap_a_wing flap_a_wing.cpp)
target_link_libraries(flap_a_wing PRIVATE flapir::physics)
