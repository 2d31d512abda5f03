# An outside project built against an installed heliflex (tests/consumer/run_consumer_test.sh
# installs one and builds this): the model libraries and the run fixture by find_package.
cmake_minimum_required(VERSION 3.25)
project(heliflex_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(heliflex 0.1 REQUIRED)
find_package(GTest REQUIRED)

add_executable(consumer_tests consumer_test.cpp)
target_link_libraries(consumer_tests PRIVATE heliflex::models heliflex::testing GTest::gtest_main)
