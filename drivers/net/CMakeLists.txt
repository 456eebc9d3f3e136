# owned by the net driver
