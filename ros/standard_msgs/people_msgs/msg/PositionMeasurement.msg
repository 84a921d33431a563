# people_msgs/PositionMeasurement, field for field as in wg-perception/people (people_msgs 1.2.0, the
# noetic release). One person's position as a detector or tracker measured it.
std_msgs/Header     header
# Name of the detector or tracker that measured it.
string              name
string              object_id
geometry_msgs/Point pos
float64             reliability
float64[9]          covariance
byte                initialization
