#include "control/qp/qps.hpp"

namespace corniche::qp {
QpsModel read_qps(const std::string& path) {
  throw QpsError(path + ": QPS reader not implemented yet");
}
QpsModel parse_qps(const std::string&, const std::string& source) {
  throw QpsError(source + ": QPS reader not implemented yet");
}
std::string format_qps(const QpsModel&) {
  return {};
}
void write_qps(const std::string&, const QpsModel&) {}
}  // namespace corniche::qp
