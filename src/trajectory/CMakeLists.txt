# The plan as functions of time (state spline, first-order-hold input,
# forces, hybrid mode list), below the transcription and the reference;
# trajectory files (JSON, README.md) with the robot's model hash.
add_library(dircon_trajectory samples.cpp first_order_hold.cpp cubic_hermite.cpp trajectory.cpp model_hash.cpp
            plan_kinematics.cpp
            trajectory_file.cpp
            cost_of_transport.cpp audit.cpp gait_metrics.cpp)
target_include_directories(dircon_trajectory PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dircon_trajectory PUBLIC dircon_multibody nlohmann_json::nlohmann_json
                      PRIVATE yaml-cpp OpenSSL::Crypto)
