# owned by the xsens driver
