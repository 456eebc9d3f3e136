# owned by the robosense driver
