# One frame of the tactile glove's force sensors: segments 0-4 are the fingers (thumb, index,
# middle, ring, pinky), 5-8 the rows of the 4x4 palm grid (row 0 nearest the fingers). The IMU
# orientations of the same frame are a geometry_msgs/PoseArray with the same stamp.
Header header
Segment[9] segments
