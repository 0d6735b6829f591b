ekfslam_add_module(sim
  SOURCES
    wall_scene.cpp
    albedo_texture.cpp
    triangle_mesh.cpp
    ray_scene.cpp
    terrain.cpp
    loop_trajectory.cpp
    tof_camera.cpp
    scenarios.cpp
    simulation.cpp
    loop_renderer.cpp
    feature_simulation.cpp
    twin_rooms.cpp
  DEPS ekfslam::io ekfslam::feature_types ekfslam::camera ekfslam::core embree opencv_core opencv_imgproc
  COMPONENT sim)
