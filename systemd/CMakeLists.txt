# The files that make armapd a system service: the unit, its user, its scan folder and the udev
# names of its devices. Paths are relative to the install prefix; systemd, tmpfiles, sysusers and
# udev read <prefix>/lib/... for prefix /usr (a Debian package). armapd.service names
# /usr/bin/armapd, so another prefix needs a drop-in overriding ExecStart=.
install(FILES armapd.service DESTINATION lib/systemd/system)
install(FILES armap.sysusers DESTINATION lib/sysusers.d RENAME armap.conf)
install(FILES armap.conf DESTINATION lib/tmpfiles.d)
install(FILES 60-armap.rules DESTINATION lib/udev/rules.d)
