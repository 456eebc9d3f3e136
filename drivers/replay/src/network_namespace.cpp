#include "armap/replay/network_namespace.hpp"

#include <linux/if_addr.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>
#include <net/if.h>
#include <sched.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cerrno>
#include <cstring>
#include <system_error>

namespace armap::replay {

namespace {

// The netlink macros are C casts (-Wold-style-cast); the same arithmetic, typed.
constexpr std::size_t align4(std::size_t n) { return (n + 3) & ~std::size_t{3}; }
constexpr std::size_t kHeaderBytes = align4(sizeof(nlmsghdr));
constexpr std::size_t message_length(std::size_t body) { return kHeaderBytes + body; }
constexpr std::size_t attribute_length(std::size_t data) { return align4(sizeof(rtattr)) + data; }
constexpr std::size_t attribute_space(std::size_t data) { return align4(attribute_length(data)); }

// One rtnetlink request and its acknowledgement; returns 0 or the errno the kernel answered.
int netlink_request(nlmsghdr* request) {
  const int fd = ::socket(AF_NETLINK, SOCK_RAW | SOCK_CLOEXEC, NETLINK_ROUTE);
  if (fd < 0) return errno;
  sockaddr_nl kernel{};
  kernel.nl_family = AF_NETLINK;
  request->nlmsg_flags |= NLM_F_REQUEST | NLM_F_ACK;
  request->nlmsg_seq = 1;
  int result = 0;
  if (::sendto(fd, request, request->nlmsg_len, 0, reinterpret_cast<sockaddr*>(&kernel), sizeof kernel) < 0) {
    result = errno;
  } else {
    std::array<char, 4096> buf{};
    const ssize_t n = ::recv(fd, buf.data(), buf.size(), 0);
    if (n < 0) {
      result = errno;
    } else {
      const auto* reply = reinterpret_cast<const nlmsghdr*>(buf.data());
      if (static_cast<std::size_t>(n) >= kHeaderBytes + sizeof(nlmsgerr) && reply->nlmsg_type == NLMSG_ERROR) {
        // 0 is the acknowledgement; otherwise the negated errno.
        result = -reinterpret_cast<const nlmsgerr*>(buf.data() + kHeaderBytes)->error;
      } else {
        result = EPROTO;
      }
    }
  }
  ::close(fd);
  return result;
}

unsigned interface_index(const std::string& interface) {
  const unsigned index = if_nametoindex(interface.c_str());
  if (index == 0) throw std::system_error(errno, std::generic_category(), "interface " + interface);
  return index;
}

}  // namespace

int enter_private_network_namespace() {
  if (::unshare(CLONE_NEWNET) != 0) return errno;
  set_interface_up("lo");  // a new namespace's lo is down; 127.0.0.1/8 appears when it comes up
  return 0;
}

void set_interface_up(const std::string& interface) {
  struct {
    nlmsghdr header;
    ifinfomsg info;
  } request{};
  request.header.nlmsg_len = static_cast<std::uint32_t>(message_length(sizeof(ifinfomsg)));
  request.header.nlmsg_type = RTM_NEWLINK;
  request.info.ifi_family = AF_UNSPEC;
  request.info.ifi_index = static_cast<int>(interface_index(interface));
  request.info.ifi_flags = IFF_UP;
  request.info.ifi_change = IFF_UP;
  if (const int e = netlink_request(&request.header); e != 0) {
    throw std::system_error(e, std::generic_category(), "bringing " + interface + " up");
  }
}

void add_interface_address(const std::string& interface, const io::Ipv4Address& address) {
  struct {
    nlmsghdr header;
    ifaddrmsg addr;
    std::array<char, 2 * attribute_space(4)> attributes;
  } request{};
  request.header.nlmsg_len = static_cast<std::uint32_t>(message_length(sizeof(ifaddrmsg)));
  request.header.nlmsg_type = RTM_NEWADDR;
  request.header.nlmsg_flags = NLM_F_CREATE | NLM_F_EXCL;
  request.addr.ifa_family = AF_INET;
  request.addr.ifa_prefixlen = 32;
  request.addr.ifa_scope = RT_SCOPE_UNIVERSE;
  request.addr.ifa_index = interface_index(interface);
  for (const unsigned short type : {IFA_LOCAL, IFA_ADDRESS}) {
    char* at = reinterpret_cast<char*>(&request) + align4(request.header.nlmsg_len);
    rtattr attribute{};
    attribute.rta_type = type;
    attribute.rta_len = static_cast<unsigned short>(attribute_length(4));
    std::memcpy(at, &attribute, sizeof attribute);
    std::memcpy(at + align4(sizeof(rtattr)), address.data(), 4);
    request.header.nlmsg_len = static_cast<std::uint32_t>(align4(request.header.nlmsg_len) + attribute_space(4));
  }
  const int e = netlink_request(&request.header);
  if (e != 0 && e != EEXIST) {
    throw std::system_error(e, std::generic_category(),
                            "adding " + io::format_ipv4(address) + "/32 to " + interface);
  }
}

}  // namespace armap::replay
