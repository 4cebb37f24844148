// Debian 12's CivetWeb 1.15 loads OpenSSL at run time (dlopen "libssl.so", dlsym of each
// function) and binds SSL_get_peer_certificate, which OpenSSL 3.0 no longer exports (it became
// a macro for SSL_get1_peer_certificate): the null pointer crashes the server on the first TLS
// request (the stock `civetweb` binary too, 2026-12-20). This library has the soname
// "libssl.so", is loaded before CivetWeb's dlopen (which then returns it), defines the missing
// function with its 1.1 meaning (the peer certificate, reference count incremented, as
// SSL_get1_peer_certificate does) and finds every other symbol in its dependency libssl.so.3.
#include <openssl/ssl.h>

#undef SSL_get_peer_certificate
extern "C" X509* SSL_get_peer_certificate(const SSL* s);
extern "C" X509* SSL_get_peer_certificate(const SSL* s) { return SSL_get1_peer_certificate(s); }
