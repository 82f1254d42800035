# A radar config with a key that does not exist (max_range without its unit).
bag:
  radar_topic: /ti_mmwave/radar_scan_pcl
fields:
  doppler: velocity
filter:
  max_range: 50
