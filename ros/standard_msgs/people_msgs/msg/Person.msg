# people_msgs/Person, field for field as in wg-perception/people (people_msgs 1.2.0).
string              name
geometry_msgs/Point position
geometry_msgs/Point velocity
float64             reliability
string[]            tagnames
string[]            tags
