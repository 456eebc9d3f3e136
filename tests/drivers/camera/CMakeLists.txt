# tests of drivers/camera
