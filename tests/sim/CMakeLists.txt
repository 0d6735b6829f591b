ekfslam_add_test(test_sim
  SOURCES test_tof_camera.cpp test_albedo_texture.cpp test_ray_scene.cpp test_loop_trajectory.cpp
          test_simulation.cpp test_feature_simulation.cpp test_loop_renderer.cpp
          test_stress_scenarios.cpp test_twin_rooms.cpp
  DEPS ekfslam::sim ekfslam::frontend ekfslam::io ekfslam::eval)
