// DDS Security with Cyclone's packaged plugins (authentication PKI-DH, access control by signed
// permissions, AES-GCM crypto), set up per participant from one folder of files that
// scripts/dds-security/make-certs.sh writes for each role (daemon, pad, viewer):
//   identity_ca.pem  permissions_ca.pem  governance.p7s  cert.pem  key.pem  permissions.p7s
// The files are checked here before Cyclone sees them (check_security_files), because Cyclone
// refuses a bad one with nothing but "Error" from dds_create_participant: a field operator needs
// to read which file is wrong and why (missing, not PEM, expired, not signed by the identity CA,
// a key of another certificate).
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

#include <dds/dds.h>

namespace armap::daemon::dds {

struct SecurityFiles {
  std::string identity_ca, permissions_ca, governance, certificate, private_key, permissions;

  // The six files of a role's folder, by their names above.
  static SecurityFiles in_folder(const std::string& dir);
};

// A rig's or a command line's folder option: its files, none for an empty one (security off).
std::optional<SecurityFiles> security_files_in(const std::string& folder);

class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws SecurityError naming the file and what is wrong with it: missing or unreadable, a
// certificate that is not PEM, not yet valid or expired (with its dates), not issued by the
// identity CA, a private key that is not the certificate's, a governance or permissions file that
// is not S/MIME signed by the permissions CA.
void check_security_files(const SecurityFiles& files);

// `files` after check_security_files (none stays none): for a constructor's initialiser list.
const std::optional<SecurityFiles>& checked(const std::optional<SecurityFiles>& files);

// Cyclone's security properties on a participant's QoS: the three plugins (from the folder this
// build found them in, ARMAP_DDS_SECURITY_PLUGIN_DIR) and the six files as file: URIs (absolute).
void set_security_qos(dds_qos_t* qos, const SecurityFiles& files);

}  // namespace armap::daemon::dds
