# An outside project using the installed vacts package (README "From C++"):
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=<install prefix>
#   cmake --build build-example && build-example/capacity_margin studies/paper/case_study.yaml
cmake_minimum_required(VERSION 3.22)
project(vacts_example_cpp LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(vacts 0.1 REQUIRED COMPONENTS study wrench)
add_executable(capacity_margin capacity_margin.cpp)
# vacts::study loads the file and vacts::wrench analyses it; vacts::vacts would bring every area.
target_link_libraries(capacity_margin PRIVATE vacts::study vacts::wrench)
