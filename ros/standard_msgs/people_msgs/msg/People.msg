# people_msgs/People, field for field as in wg-perception/people (people_msgs 1.2.0).
std_msgs/Header header
people_msgs/Person[] people
