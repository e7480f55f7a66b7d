/* The UDP stream (see stream.h): datagrams are written byte by byte in little-endian order, so the
   layout is the same on any host; a send that fails is counted, never stops the run. */
#include <arpa/inet.h>
#include <errno.h>
#include <netinet/in.h>
#include <poll.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "error.h"
#include "stream.h"

static void put_u32(unsigned char *p, uint32_t v) {
  for (int i = 0; i < 4; i++) p[i] = (unsigned char)(v >> (8 * i));
}
static void put_u64(unsigned char *p, uint64_t v) {
  for (int i = 0; i < 8; i++) p[i] = (unsigned char)(v >> (8 * i));
}
static void put_f64(unsigned char *p, double x) {
  uint64_t v;
  memcpy(&v, &x, 8);
  put_u64(p, v);
}
static uint32_t get_u32(const unsigned char *p) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; i--) v = (v << 8) | p[i];
  return v;
}
static uint64_t get_u64(const unsigned char *p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; i--) v = (v << 8) | p[i];
  return v;
}
static double get_f64(const unsigned char *p) {
  uint64_t v = get_u64(p);
  double x;
  memcpy(&x, &v, 8);
  return x;
}

/* port 0 only for a socket to bind (the system picks a free port) */
static int make_addr(struct sockaddr_in *a, const char *host, int port, int bind0, char *err, size_t errlen) {
  memset(a, 0, sizeof(*a));
  a->sin_family = AF_INET;
  if (!(port >= 0 && port < 65536) || (port == 0 && !bind0)) return fe_fail(FE_ERROR, err, errlen, "port must be 1 to 65535%s, got %d", bind0 ? " (or 0: any free port)" : "", port);
  a->sin_port = htons((uint16_t)port);
  if (inet_pton(AF_INET, host, &a->sin_addr) != 1)
    return fe_fail(FE_ERROR, err, errlen, "host '%s' is not a numeric IPv4 address (e.g. 127.0.0.1)", host);
  return FE_OK;
}

static void send_raw(feStream *s, const void *buf, size_t len) {
  if (sendto(s->fd, buf, len, 0, (const struct sockaddr *)(const void *)s->addr, (socklen_t)s->addrlen) < 0)
    s->errors++;
  else s->sent++;
  if (s->file) {   // length-prefixed copy: u32 length, then the datagram
    unsigned char n[4];
    put_u32(n, (uint32_t)len);
    fwrite(n, 1, 4, s->file);
    fwrite(buf, 1, len, s->file);
  }
}

int fe_streamOpen(feStream *s, const char *host, int port, const feChannel *ch, const char *const *names,
                  const char *const *units, int n, const char *file, char *err, size_t errlen) {
  memset(s, 0, sizeof(*s));
  s->fd = -1;
  if (n < 0 || n > FE_STREAM_MAXCH)
    return fe_fail(FE_ERROR, err, errlen, "stream: %d channels, expected 0 to %d", n, FE_STREAM_MAXCH);
  struct sockaddr_in a;
  if (make_addr(&a, host, port, 0, err, errlen) != FE_OK) return FE_ERROR;
  memcpy(s->addr, &a, sizeof(a));
  s->addrlen = (int)sizeof(a);
  size_t textlen = 64;
  for (int i = 0; i < n; i++) textlen += strlen(names[i]) + strlen(units[i]) + 5;
  s->len = FE_STREAM_HEADER + 8 * (size_t)n;
  s->buf = malloc(s->len > textlen ? s->len : textlen);
  if (!s->buf) return fe_fail(FE_ERROR, err, errlen, "stream: out of memory");
  if ((s->fd = socket(AF_INET, SOCK_DGRAM, 0)) < 0) {
    fe_streamClose(s);
    return fe_fail(FE_ERROR, err, errlen, "stream: cannot open a UDP socket: %s", strerror(errno));
  }
  if (file && !(s->file = fopen(file, "wb"))) {
    int e = errno;
    fe_streamClose(s);
    return fe_fail(FE_ERROR, err, errlen, "stream: cannot write '%s': %s", file, strerror(e));
  }
  s->channel = ch;
  s->nchannel = n;
  char *t = (char *)s->buf;
  size_t k = (size_t)snprintf(t, textlen, "FERRO-CHANNELS %u %d\n", FE_STREAM_VERSION, n);
  for (int i = 0; i < n; i++) k += (size_t)snprintf(t + k, textlen - k, "%s [%s]\n", names[i], units[i]);
  send_raw(s, t, k);
  return FE_OK;
}

void fe_streamFrame(feStream *s, const feModel *m, const feData *d, long long frame) {
  unsigned char *p = s->buf;
  put_u32(p, FE_STREAM_MAGIC);
  put_u32(p + 4, FE_STREAM_VERSION);
  put_u64(p + 8, (uint64_t)frame);
  put_f64(p + 16, d->time);
  put_f64(p + 24, d->run.s_start + d->dist);
  put_u32(p + 32, (uint32_t)s->nchannel);
  put_u32(p + 36, 0);
  for (int i = 0; i < s->nchannel; i++) put_f64(p + FE_STREAM_HEADER + 8 * i, fe_channelValue(m, d, s->channel[i]));
  send_raw(s, p, s->len);
}

void fe_streamClose(feStream *s) {
  if (s->fd >= 0 && s->buf) {
    char t[64];
    int k = snprintf(t, sizeof(t), "FERRO-END %lld\n", s->sent > 0 ? s->sent - 1 : 0);
    send_raw(s, t, (size_t)k);
  }
  if (s->fd >= 0) close(s->fd);
  if (s->file) fclose(s->file);
  free(s->buf);
  s->fd = -1;
  s->file = NULL;
  s->buf = NULL;
}

int fe_listenOpen(const char *host, int port, char *err, size_t errlen) {
  struct sockaddr_in a;
  if (make_addr(&a, host, port, 1, err, errlen) != FE_OK) return -1;
  int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) { fe_fail(FE_ERROR, err, errlen, "cannot open a UDP socket: %s", strerror(errno)); return -1; }
  int big = 4 << 20;
  setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &big, sizeof(big));   // the kernel caps it; best effort
  if (bind(fd, (struct sockaddr *)&a, sizeof(a)) < 0) {
    fe_fail(FE_ERROR, err, errlen, "cannot bind %s:%d: %s", host, port, strerror(errno));
    close(fd);
    return -1;
  }
  return fd;
}

int fe_socketPort(int fd) {
  struct sockaddr_in a;
  socklen_t n = sizeof(a);
  if (getsockname(fd, (struct sockaddr *)&a, &n) < 0) return -1;
  return ntohs(a.sin_port);
}

long fe_streamRecv(int fd, unsigned char *buf, size_t cap, double timeout) {
  struct pollfd p = { fd, POLLIN, 0 };
  int ms = timeout < 0 ? -1 : (int)(timeout * 1000);
  int r = poll(&p, 1, ms);
  if (r <= 0) return r == 0 ? 0 : -1;
  return (long)recv(fd, buf, cap, 0);
}

int fe_streamDecode(const unsigned char *buf, size_t len, uint64_t *frame, double *time, double *dist,
                    uint32_t *n, double *values, uint32_t cap) {
  if (len < FE_STREAM_HEADER || get_u32(buf) != FE_STREAM_MAGIC || get_u32(buf + 4) != FE_STREAM_VERSION)
    return FE_ERROR;
  *n = get_u32(buf + 32);
  if (len != FE_STREAM_HEADER + 8 * (size_t)*n || *n > cap) return FE_ERROR;
  *frame = get_u64(buf + 8);
  *time = get_f64(buf + 16);
  *dist = get_f64(buf + 24);
  for (uint32_t i = 0; i < *n; i++) values[i] = get_f64(buf + FE_STREAM_HEADER + 8 * i);
  return FE_OK;
}

int fe_udpSend(const char *host, int port, const char *text, char *err, size_t errlen) {
  struct sockaddr_in a;
  if (make_addr(&a, host, port, 0, err, errlen) != FE_OK) return FE_ERROR;
  int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return fe_fail(FE_ERROR, err, errlen, "cannot open a UDP socket: %s", strerror(errno));
  long r = (long)sendto(fd, text, strlen(text), 0, (struct sockaddr *)&a, sizeof(a));
  int e = errno;
  close(fd);
  if (r < 0) return fe_fail(FE_ERROR, err, errlen, "cannot send to %s:%d: %s", host, port, strerror(e));
  return FE_OK;
}
