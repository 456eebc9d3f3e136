#include "armap/net/pcap_source.hpp"

#include <algorithm>
#include <cstring>

#include "armap/io/io_error.hpp"

namespace armap::net {

PcapSource::PcapSource(const std::string& path, PcapSourceOptions options)
    : options_(std::move(options)), reader_(path) {
  // A lidar packet is 1248 bytes; reserving the largest frame up front keeps next() from ever
  // growing the record buffer.
  record_.data.reserve(io::kUdpFrameOverhead + io::kMaxUdpPayload + 64);
}

int PcapSource::match(const io::UdpView& view) const {
  const auto& bindings = options_.bindings;
  if (bindings.empty()) return kNoBinding;
  constexpr io::Ipv4Address kAny{};
  for (std::size_t i = 0; i < bindings.size(); ++i) {
    const UdpBinding& b = bindings[i];
    if (b.port == 0 || view.dst.port != b.port) continue;
    if (options_.match_destination_ip && b.local_ip != kAny && view.dst.ip != b.local_ip) continue;
    if (options_.match_source_ip && b.expected_src_ip && view.src.ip != *b.expected_src_ip) continue;
    return static_cast<int>(i);
  }
  return -1;
}

std::size_t PcapSource::next(DatagramBatch& batch) {
  batch.clear();
  while (!end_ && !batch.full()) {
    try {
      if (!reader_.next(record_)) {
        end_ = true;
        break;
      }
    } catch (const io::IoError& e) {
      // Everything before the bad record has been delivered; the stream ends here with the reason.
      end_ = true;
      error_ = e.what();
      failure_ = std::current_exception();
      break;
    }
    ++stats_.records;
    file_bytes_read_ += io::kPcapRecordHeaderSize + record_.data.size();
    if (record_.data.size() < record_.orig_len) ++stats_.cut_frames;
    io::UdpView view;
    const char* why = nullptr;
    if (!io::parse_udp_frame(record_.data, reader_.linktype(), view, &why)) {
      ++stats_.not_udp;
      stats_.last_not_udp_reason = why;
      continue;
    }
    const int binding = match(view);
    if (binding < 0) {
      ++stats_.unmatched;
      continue;
    }
    Datagram& d = batch.slot(0);
    d.host_ns = record_.host_ns;
    d.src = view.src;
    d.dst = view.dst;
    d.binding = static_cast<std::uint16_t>(binding);
    d.wire_size = static_cast<std::uint32_t>(view.payload.size());
    d.size = static_cast<std::uint32_t>(std::min(view.payload.size(), batch.slot_bytes()));
    if (d.size > 0) std::memcpy(batch.slot_data(0), view.payload.data(), d.size);
    if (d.truncated()) ++stats_.truncated;
    ++stats_.datagrams;
    batch.commit(1);
  }
  if (batch.empty() && failure_ && options_.rethrow_errors) std::rethrow_exception(failure_);
  return batch.size();
}

}  // namespace armap::net
