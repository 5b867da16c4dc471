#include "hgi/bow/descriptor_files.h"

#include <cstring>
#include <regex>

#include "hgi/bow/file_bytes.h"
#include "hgi/util/error.h"

namespace hgi::bow {

namespace {

constexpr char kNpyMagic[] = "\x93NUMPY";
constexpr std::size_t kNpyMagicBytes = 6;
constexpr std::size_t kNpyHeaderAlignment = 64;  // NumPy pads its header to a multiple of 64
constexpr const char* kStorageName = "descriptors";

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool IsNpy(const std::string& path) { return EndsWith(path, ".npy"); }

cv::Mat ReadNpy(const std::string& path) {
  const std::string bytes = ReadFileBytes(path);
  if (bytes.size() < kNpyMagicBytes + 4 ||
      std::memcmp(bytes.data(), kNpyMagic, kNpyMagicBytes) != 0)
    throw InputError(path, "not a NumPy .npy file");
  const int major = static_cast<unsigned char>(bytes[6]);
  std::size_t header_bytes = 0, offset = 0;
  if (major == 1) {
    header_bytes = static_cast<unsigned char>(bytes[8]) |
                   (std::size_t(static_cast<unsigned char>(bytes[9])) << 8);
    offset = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw InputError(path, "truncated .npy header");
    std::uint32_t len;
    std::memcpy(&len, bytes.data() + 8, sizeof(len));
    header_bytes = len;
    offset = 12;
  } else {
    throw InputError(path, ".npy version " + std::to_string(major) + " is not supported");
  }
  if (offset + header_bytes > bytes.size()) throw InputError(path, "truncated .npy header");
  const std::string header = bytes.substr(offset, header_bytes);
  std::smatch m;
  if (!std::regex_search(header, m, std::regex("'descr':\\s*'([<|=]?)(u1|f4)'")))
    throw InputError(path, ".npy dtype must be uint8 or little-endian float32");
  const int type = m[2] == "u1" ? CV_8U : CV_32F;
  if (std::regex_search(header, std::regex("'fortran_order':\\s*True")))
    throw InputError(path, ".npy array must be in C order");
  if (!std::regex_search(header, m, std::regex("'shape':\\s*\\(\\s*(\\d+)\\s*,\\s*(\\d+)\\s*\\)")))
    throw InputError(path, ".npy array must be 2-D (descriptors x values)");
  const long long rows = std::stoll(m[1]), cols = std::stoll(m[2]);
  const std::size_t element = type == CV_8U ? 1 : 4;
  const std::size_t data = offset + header_bytes;
  if (bytes.size() - data != std::size_t(rows * cols) * element)
    throw InputError(path, "truncated .npy data: " + std::to_string(bytes.size() - data) +
                               " bytes for " + std::to_string(rows) + "x" + std::to_string(cols));
  cv::Mat out(static_cast<int>(rows), static_cast<int>(cols), type);
  if (!out.empty()) std::memcpy(out.data, bytes.data() + data, out.total() * element);
  return out;
}

void WriteNpy(const std::string& path, const cv::Mat& descriptors) {
  std::string header = std::string("{'descr': '") + (descriptors.depth() == CV_8U ? "|u1" : "<f4") +
                       "', 'fortran_order': False, 'shape': (" + std::to_string(descriptors.rows) +
                       ", " + std::to_string(descriptors.cols) + "), }";
  const std::size_t preamble = kNpyMagicBytes + 4;
  header.append(kNpyHeaderAlignment - (preamble + header.size() + 1) % kNpyHeaderAlignment, ' ');
  header += '\n';
  std::string out(kNpyMagic, kNpyMagicBytes);
  out += '\x01';
  out += '\x00';
  out += static_cast<char>(header.size() & 0xFF);
  out += static_cast<char>(header.size() >> 8);
  out += header;
  const cv::Mat continuous = descriptors.isContinuous() ? descriptors : descriptors.clone();
  out.append(reinterpret_cast<const char*>(continuous.data),
             continuous.total() * continuous.elemSize());
  WriteFileBytes(path, out);
}

}  // namespace

bool IsDescriptorFile(const std::string& path) {
  for (const char* ext : {".npy", ".yml", ".yml.gz", ".yaml", ".xml", ".xml.gz", ".json"})
    if (EndsWith(path, ext)) return true;
  return false;
}

cv::Mat ReadDescriptorFile(const std::string& path) {
  if (IsNpy(path)) return ReadNpy(path);
  cv::Mat m;
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ);
    if (!fs.isOpened()) throw InputError(path, "cannot open descriptor file");
    const cv::FileNode node = fs[kStorageName];
    if (node.empty()) throw InputError(path, "holds no matrix named \"descriptors\"");
    node >> m;
  } catch (const cv::Exception& e) {
    throw InputError(path, "malformed descriptor file: " + e.msg);
  }
  return m;
}

void WriteDescriptorFile(const std::string& path, const cv::Mat& descriptors) {
  if (descriptors.depth() != CV_8U && descriptors.depth() != CV_32F)
    throw InputError(path, "descriptors must be CV_8U or CV_32F");
  if (IsNpy(path)) return WriteNpy(path, descriptors);
  cv::FileStorage fs(path, cv::FileStorage::WRITE);
  if (!fs.isOpened()) throw InputError(path, "cannot write descriptor file");
  fs << kStorageName << descriptors;
}

}  // namespace hgi::bow
