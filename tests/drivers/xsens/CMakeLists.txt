# tests of drivers/xsens
