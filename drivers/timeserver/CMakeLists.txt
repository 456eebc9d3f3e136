# owned by the timeserver driver
