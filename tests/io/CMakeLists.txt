ekfslam_add_test(test_io
  SOURCES
    io_fixtures.cpp
    test_trajectory.cpp
    test_pose_covariance_file.cpp
    test_camera_yaml.cpp
    test_open_dataset.cpp
    test_tum_dataset.cpp
    test_tum_subsequence.cpp
    test_tof_folder.cpp
    test_sr4000.cpp
    test_real_data.cpp
  DEPS ekfslam::io opencv_core opencv_imgcodecs)
