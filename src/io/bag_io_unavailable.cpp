// Built when librosbag-storage is missing: the bag classes exist but refuse to work.
#include <fire_livwo/io/bag_io.hpp>
#include <fire_livwo/io/radar_bag_reader.hpp>
#include <fire_livwo/io/sensor_bag_reader.hpp>

#include <stdexcept>

namespace fire_livwo {
namespace {
[[noreturn]] void unavailable(const std::string& path) {
  throw std::runtime_error("ROS bag '" + path +
                           "': fire_livwo was built without librosbag-storage");
}
}  // namespace

struct BagWriter::Impl {};
struct BagReader::Impl {};

BagWriter::BagWriter(const std::string& path, BagTopics) { unavailable(path); }
void BagWriter::write(const Measurement&) {}
void BagWriter::close() {}
BagWriter::~BagWriter() = default;

BagReader::BagReader(const std::string& path, BagTopics) { unavailable(path); }
BagReader::~BagReader() = default;
bool BagReader::next(Measurement&) { return false; }
const BagReadReport& BagReader::report() const { return report_; }

struct RadarBagReader::Impl {};
RadarBagReader::RadarBagReader(const std::string& path, RadarBagOptions) { unavailable(path); }
RadarBagReader::~RadarBagReader() = default;
bool RadarBagReader::next(RadarBagItem&) { return false; }

struct SensorBagReader::Impl {
  SensorBagConfig cfg;
  SensorBagReport report;
  PointCloudMessage cloud;
};
SensorBagReader::SensorBagReader(const std::string& path, SensorBagConfig, SensorBagReaderOptions) {
  unavailable(path);
}
SensorBagReader::~SensorBagReader() = default;
bool SensorBagReader::next(Measurement&) { return false; }
const PointCloudMessage& SensorBagReader::last_radar_cloud() const { return impl_->cloud; }
const SensorBagReport& SensorBagReader::report() const { return impl_->report; }
const SensorBagConfig& SensorBagReader::config() const { return impl_->cfg; }

}  // namespace fire_livwo
