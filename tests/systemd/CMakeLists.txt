# systemd/ checked with systemd's own tools (systemd-analyze verify and security, systemd-sysusers,
# systemd-tmpfiles --root), each also shown to fail on a broken copy: systemd_files_test.py.
# Exit 77 = skipped: the tool is missing (or, for tmpfiles, not root).
foreach(_check verify security tmpfiles)
  add_test(NAME systemd_${_check}_test
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/systemd_files_test.py ${_check} ${PROJECT_SOURCE_DIR})
  set_tests_properties(systemd_${_check}_test PROPERTIES LABELS "systemd" TIMEOUT 120 SKIP_RETURN_CODE 77)
endforeach()
