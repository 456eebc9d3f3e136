# owned by the camera driver
