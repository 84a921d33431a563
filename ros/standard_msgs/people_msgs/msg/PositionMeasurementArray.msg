# people_msgs/PositionMeasurementArray, field for field as in wg-perception/people (people_msgs 1.2.0).
std_msgs/Header          header
# Every person measured.
people_msgs/PositionMeasurement[] people
# Co-occurrence matrix between people (may be empty).
float32[] cooccurrence
