# /etc/offboard/daemon.yaml: `offboard daemon`'s flags, without the dashes (offboard daemon --help
# lists them all); flags on the unit's command line win. Unknown keys are refused, naming this file.
connect: serial:///dev/ttyS1:921600      # PX4's TELEM2 (MAV_1_CONFIG 102, SER_TEL2_BAUD 921600)
map: /etc/offboard/map.yaml
vehicle: px4_sih_quadx                   # a bundled name or a file
rate: 100                                # setpoints, Hz (57600 baud: 50 at most)
control: unix:///run/offboard/offboard.sock
log_dir: /var/log/offboard               # each mission's CSV log and summary
log_dir_max_mb: 200
connect_timeout: 10
