ekfslam_add_test(test_camera SOURCES test_pinhole_camera.cpp DEPS ekfslam::camera)
