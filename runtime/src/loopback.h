// TCP on 127.0.0.1: a port nobody listens on, and whether somebody listens on one (a ROS master started by
// pgcd-run or by a test is ready when its port answers).
#pragma once

namespace pgcd::runtime {

int free_loopback_port();              // -1 when the system gives none
bool loopback_port_answers(int port);  // a connection to 127.0.0.1:port succeeds

}  // namespace pgcd::runtime
