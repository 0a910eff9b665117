add_library(mmprint_kinematics
  src/dh_chain.cpp
  src/dls_ik.cpp
  src/newton_euler.cpp
  src/platform_guide.cpp
  src/robot_model.cpp)
add_library(mmprint::kinematics ALIAS mmprint_kinematics)
target_include_directories(mmprint_kinematics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mmprint_kinematics PUBLIC mmprint::core Eigen3::Eigen)
mmprint_warnings(mmprint_kinematics)
