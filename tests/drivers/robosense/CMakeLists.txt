# tests of drivers/robosense
