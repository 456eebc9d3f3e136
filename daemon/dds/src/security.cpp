#include "armap/daemon/dds/security.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#ifndef ARMAP_DDS_SECURITY_PLUGIN_DIR
#error "ARMAP_DDS_SECURITY_PLUGIN_DIR: the folder of libdds_security_auth.so (daemon/dds/CMakeLists.txt finds it)"
#endif

namespace armap::daemon::dds {

namespace {

namespace fs = std::filesystem;

template <typename T, void (*Free)(T*)>
struct Freer {
  void operator()(T* p) const { Free(p); }
};
using X509Ptr = std::unique_ptr<X509, Freer<X509, X509_free>>;
using KeyPtr = std::unique_ptr<EVP_PKEY, Freer<EVP_PKEY, EVP_PKEY_free>>;
using StorePtr = std::unique_ptr<X509_STORE, Freer<X509_STORE, X509_STORE_free>>;
using StoreCtxPtr = std::unique_ptr<X509_STORE_CTX, Freer<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Freer<PKCS7, PKCS7_free>>;
void free_bio(BIO* b) { BIO_free(b); }
using BioPtr = std::unique_ptr<BIO, Freer<BIO, free_bio>>;

// OpenSSL's reason for the last failure, and its error queue emptied.
std::string openssl_reason() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return "no reason given";
  char text[256];
  ERR_error_string_n(e, text, sizeof text);
  return text;
}

BioPtr open_file(const std::string& path, const char* what) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw SecurityError(std::string(what) + " " + path + ": " + (fs::exists(path, ec) ? "not a file" : "no such file"));
  }
  BioPtr bio(BIO_new_file(path.c_str(), "r"));
  if (!bio) throw SecurityError(std::string(what) + " " + path + ": cannot read it: " + std::strerror(errno));
  return bio;
}

std::string asn1_time(const ASN1_TIME* t) {
  BioPtr mem(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(mem.get(), t);
  char* data = nullptr;
  const long n = BIO_get_mem_data(mem.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

X509Ptr read_certificate(const std::string& path, const char* what) {
  BioPtr bio = open_file(path, what);
  X509Ptr cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) throw SecurityError(std::string(what) + " " + path + ": not a PEM certificate (" + openssl_reason() + ")");
  const ASN1_TIME* not_before = X509_get0_notBefore(cert.get());
  const ASN1_TIME* not_after = X509_get0_notAfter(cert.get());
  if (X509_cmp_current_time(not_before) > 0) {
    throw SecurityError(std::string(what) + " " + path + ": not valid before " + asn1_time(not_before));
  }
  if (X509_cmp_current_time(not_after) < 0) {
    throw SecurityError(std::string(what) + " " + path + ": expired on " + asn1_time(not_after));
  }
  return cert;
}

StorePtr store_of(X509* ca) {
  StorePtr store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), ca) != 1) throw SecurityError("OpenSSL: " + openssl_reason());
  return store;
}

void check_issued_by(X509* cert, X509* ca, const std::string& cert_path, const std::string& ca_path) {
  const StorePtr store = store_of(ca);
  StoreCtxPtr ctx(X509_STORE_CTX_new());
  if (!ctx || X509_STORE_CTX_init(ctx.get(), store.get(), cert, nullptr) != 1) {
    throw SecurityError("OpenSSL: " + openssl_reason());
  }
  if (X509_verify_cert(ctx.get()) != 1) {
    throw SecurityError("certificate " + cert_path + ": not issued by the identity CA " + ca_path + " (" +
                        X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())) + ")");
  }
}

// A governance or permissions document: S/MIME, signed by the permissions CA.
void check_signed(const std::string& path, const char* what, X509* permissions_ca, const std::string& ca_path) {
  BioPtr bio = open_file(path, what);
  BIO* content = nullptr;
  Pkcs7Ptr p7(SMIME_read_PKCS7(bio.get(), &content));
  BioPtr content_owner(content);
  if (!p7) throw SecurityError(std::string(what) + " " + path + ": not an S/MIME signed document (" + openssl_reason() + ")");
  const StorePtr store = store_of(permissions_ca);
  BioPtr out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1) {
    throw SecurityError(std::string(what) + " " + path + ": not signed by the permissions CA " + ca_path + " (" +
                        openssl_reason() + ")");
  }
}

std::string file_uri(const std::string& path) { return "file:" + fs::absolute(path).lexically_normal().string(); }

}  // namespace

SecurityFiles SecurityFiles::in_folder(const std::string& dir) {
  const fs::path d(dir);
  return {(d / "identity_ca.pem").string(), (d / "permissions_ca.pem").string(), (d / "governance.p7s").string(),
          (d / "cert.pem").string(),        (d / "key.pem").string(),            (d / "permissions.p7s").string()};
}

void check_security_files(const SecurityFiles& f) {
  const X509Ptr identity_ca = read_certificate(f.identity_ca, "identity CA");
  const X509Ptr permissions_ca = read_certificate(f.permissions_ca, "permissions CA");
  const X509Ptr cert = read_certificate(f.certificate, "certificate");
  check_issued_by(cert.get(), identity_ca.get(), f.certificate, f.identity_ca);
  {
    BioPtr bio = open_file(f.private_key, "private key");
    KeyPtr key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
    if (!key) throw SecurityError("private key " + f.private_key + ": not a PEM private key (" + openssl_reason() + ")");
    if (X509_check_private_key(cert.get(), key.get()) != 1) {
      ERR_clear_error();
      throw SecurityError("private key " + f.private_key + ": not the key of certificate " + f.certificate);
    }
  }
  check_signed(f.governance, "governance", permissions_ca.get(), f.permissions_ca);
  check_signed(f.permissions, "permissions", permissions_ca.get(), f.permissions_ca);
}

std::optional<SecurityFiles> security_files_in(const std::string& folder) {
  if (folder.empty()) return std::nullopt;
  return SecurityFiles::in_folder(folder);
}

const std::optional<SecurityFiles>& checked(const std::optional<SecurityFiles>& files) {
  if (files) check_security_files(*files);
  return files;
}

void set_security_qos(dds_qos_t* qos, const SecurityFiles& f) {
  const std::string dir = ARMAP_DDS_SECURITY_PLUGIN_DIR;
  const auto plugin = [&](const char* kind, const char* lib, const char* init, const char* fini) {
    const std::string prefix = std::string("dds.sec.") + kind + ".library.";
    dds_qset_prop(qos, (prefix + "path").c_str(), (dir + "/lib" + lib + ".so").c_str());
    dds_qset_prop(qos, (prefix + "init").c_str(), init);
    dds_qset_prop(qos, (prefix + "finalize").c_str(), fini);
  };
  plugin("auth", "dds_security_auth", "init_authentication", "finalize_authentication");
  plugin("crypto", "dds_security_crypto", "init_crypto", "finalize_crypto");
  plugin("access", "dds_security_ac", "init_access_control", "finalize_access_control");
  dds_qset_prop(qos, "dds.sec.auth.identity_ca", file_uri(f.identity_ca).c_str());
  dds_qset_prop(qos, "dds.sec.auth.identity_certificate", file_uri(f.certificate).c_str());
  dds_qset_prop(qos, "dds.sec.auth.private_key", file_uri(f.private_key).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions_ca", file_uri(f.permissions_ca).c_str());
  dds_qset_prop(qos, "dds.sec.access.governance", file_uri(f.governance).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions", file_uri(f.permissions).c_str());
}

}  // namespace armap::daemon::dds
