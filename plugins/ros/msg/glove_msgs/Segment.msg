# One segment of the tactile glove: up to four Velostat sensors, as the controller reads them
# (the divider voltage, V). A finger uses force[0] (proximal) and force[1] (distal); a palm row
# its four cells from the radial side. Unused slots are 0.
float32[4] force
