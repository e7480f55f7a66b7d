/* Live state streaming over UDP: the channel list once as a text datagram, then one little-endian
   binary datagram a frame (layout in doc/realtime.md), optionally copied to a local file; and the
   receiving side used by `ferro listen`. POSIX sockets, plain C, no Lua. */
#ifndef FERRO_STREAM_H
#define FERRO_STREAM_H

#include <stdint.h>
#include <stdio.h>

#include "model.h"
#include "output.h"

#define FE_STREAM_MAGIC 0x4f525246u   // "FRRO" read as little-endian bytes
#define FE_STREAM_VERSION 1u
#define FE_STREAM_HEADER 40           // bytes before the channel values
#define FE_STREAM_MAXCH 4096          // channels a frame at most (a datagram stays under 64 kB)

typedef struct {
  int fd;                 // UDP socket, -1: closed
  unsigned char addr[32]; // destination (struct sockaddr_in, kept opaque here)
  int addrlen;
  const feChannel *channel;  // channels sent (the caller keeps them alive)
  int nchannel;
  unsigned char *buf;     // one datagram, allocated at open
  size_t len;             // its length
  FILE *file;             // optional copy of every datagram (length-prefixed), or NULL
  long long sent;         // datagrams sent
  long long errors;       // sends that failed (counted, never stop the run)
} feStream;

// opens a UDP sender to host:port (a numeric IPv4 address) and sends the channel list as text:
// "FERRO-CHANNELS 1 <n>\n<name> [<unit>]\n..."; file (or NULL) receives a copy of every datagram
int fe_streamOpen(feStream *s, const char *host, int port, const feChannel *ch, const char *const *names,
                  const char *const *units, int n, const char *file, char *err, size_t errlen);
// one frame: header (magic, version, frame, time, distance, count) and the channel values
void fe_streamFrame(feStream *s, const feModel *m, const feData *d, long long frame);
// the closing text datagram "FERRO-END <frames>"
void fe_streamClose(feStream *s);

// the receiving side: binds host:port (UDP; port 0: a free port, fe_socketPort tells which); fe_streamRecv waits up to timeout s for a datagram
int fe_listenOpen(const char *host, int port, char *err, size_t errlen);
int fe_socketPort(int fd);
long fe_streamRecv(int fd, unsigned char *buf, size_t cap, double timeout);
// decodes a binary frame; FE_ERROR if it is not one (wrong magic, version or length)
int fe_streamDecode(const unsigned char *buf, size_t len, uint64_t *frame, double *time, double *dist,
                    uint32_t *n, double *values, uint32_t cap);
// sends one text datagram to host:port (commands to a running simulation, tests)
int fe_udpSend(const char *host, int port, const char *text, char *err, size_t errlen);

#endif
