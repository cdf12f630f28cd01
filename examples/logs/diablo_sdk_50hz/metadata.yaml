rosbag2_bagfile_information:
  compression_format: ''
  compression_mode: ''
  custom_data: null
  duration:
    nanoseconds: 2980000000
  files:
  - duration:
      nanoseconds: 2980000000
    message_count: 300
    path: diablo_sdk_50hz.mcap
    starting_time:
      nanoseconds_since_epoch: 1767225600001000000
  message_count: 300
  relative_file_paths:
  - diablo_sdk_50hz.mcap
  ros_distro: rosbags
  starting_time:
    nanoseconds_since_epoch: 1767225600001000000
  storage_identifier: mcap
  topics_with_message_count:
  - message_count: 150
    topic_metadata:
      name: /diablo/sensor/Imu
      offered_qos_profiles: ''
      serialization_format: cdr
      type: sensor_msgs/msg/Imu
      type_description_hash: 
        RIHS01_7d9a00ff131080897a5ec7e26e315954b8eae3353c3f995c55faf71574000b5b
  - message_count: 150
    topic_metadata:
      name: /diablo/sensor/Motors
      offered_qos_profiles: ''
      serialization_format: cdr
      type: motion_msgs/msg/LegMotors
      type_description_hash: 
        RIHS01_e7f49db7dea34e3ac7a4e9b59f8e9167bf51b489981c653ee882f4e752ab6122
  version: 8
