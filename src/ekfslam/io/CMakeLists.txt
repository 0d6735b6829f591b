ekfslam_add_module(io
  SOURCES
    text_fields.cpp
    output_folder.cpp
    trajectory.cpp
    pose_covariance_file.cpp
    camera_yaml.cpp
    image_loading.cpp
    dataset.cpp
    tum_lists.cpp
    tum_dataset.cpp
    tof_frame_list.cpp
    tof_folder_dataset.cpp
    tof_folder_writer.cpp
    sr4000_dat.cpp
    camera_fit.cpp
    sr4000_dataset.cpp
  DEPS ekfslam::camera ekfslam::core opencv_core opencv_imgproc opencv_imgcodecs yaml-cpp)
