# tests of drivers/timeserver
