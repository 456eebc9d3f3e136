# tests of drivers/net
