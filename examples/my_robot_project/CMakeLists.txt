# A user's own project built against an installed dircon suite:
#   cmake --install <suite build dir> --prefix <P>
#   cmake -S examples/my_robot_project -B <b> -DCMAKE_PREFIX_PATH=<P> && cmake --build <b>
#   <b>/swing_up lab_arm/model.yaml
# It is not part of the suite's own build (CTest test install_and_build_example
# builds it against a temporary prefix).
cmake_minimum_required(VERSION 3.22)
project(my_robot_project LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(dircon 0.1 REQUIRED)

add_executable(swing_up swing_up.cpp)
target_link_libraries(swing_up PRIVATE dircon::transcription)
