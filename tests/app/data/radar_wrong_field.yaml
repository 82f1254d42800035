# A radar config whose Doppler field is not in the TI driver's clouds (they call it "velocity").
bag:
  radar_topic: /ti_mmwave/radar_scan_pcl
  trigger_topic: /sensor_platform/radar_right/trigger
fields:
  doppler: doppler
