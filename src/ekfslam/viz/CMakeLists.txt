ekfslam_add_module(viz
  SOURCES plot_area.cpp overlay.cpp overlay_recorder.cpp trajectory_plot.cpp voxel_map.cpp
          ply_writer.cpp map_image.cpp
  DEPS ekfslam::pipeline ekfslam::frontend ekfslam::io ekfslam::core
       opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio
  COMPONENT tools)
