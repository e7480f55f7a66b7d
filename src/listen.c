/* The stream receiver (see listen.h): binds 127.0.0.1 unless --host names another address, writes
   the channel list as a CSV header and one row a frame (%.17g: the doubles exactly), and stops at
   the sender's end datagram, after --frames frames, or after --timeout s without a datagram. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "listen.h"
#include "stream.h"

typedef struct {
  const char *host, *out;
  int port;
  long long frames;       // stop after this many (0: at the end datagram)
  double timeout;         // s without a datagram before giving up (< 0: wait for ever)
} ListenArgs;

static int usage(void) {
  fprintf(stderr, "usage: ferro listen PORT [--host ADDR] [--out FILE] [--frames N] [--timeout S]\n"
                  "  receives a ferro stream on ADDR:PORT (default 127.0.0.1) and prints it as CSV\n");
  return 2;
}

static int parse_args(int argc, char **argv, ListenArgs *a) {
  *a = (ListenArgs){ "127.0.0.1", NULL, 0, 0, -1 };
  if (argc < 2) return 0;
  char *end;
  a->port = (int)strtol(argv[1], &end, 10);
  if (*end || a->port < 0 || a->port > 65535) { fprintf(stderr, "ferro listen: PORT must be 0 (any free port) to 65535, got '%s'\n", argv[1]); return 0; }
  for (int i = 2; i < argc; i++) {
    if (i + 1 >= argc) { fprintf(stderr, "ferro listen: '%s' needs a value\n", argv[i]); return 0; }
    const char *v = argv[++i];
    if (strcmp(argv[i - 1], "--host") == 0) a->host = v;
    else if (strcmp(argv[i - 1], "--out") == 0) a->out = v;
    else if (strcmp(argv[i - 1], "--frames") == 0) a->frames = strtoll(v, NULL, 10);
    else if (strcmp(argv[i - 1], "--timeout") == 0) a->timeout = strtod(v, NULL);
    else { fprintf(stderr, "ferro listen: unknown option '%s'\n", argv[i - 1]); return 0; }
  }
  return 1;
}

/* the channel list datagram as a CSV header: "frame,time [s],s [m],name [unit],..." */
static void write_header(FILE *f, const char *text) {
  fputs("frame,time [s],s [m]", f);
  const char *p = strchr(text, '\n');
  while (p && p[1]) {
    const char *q = strchr(p + 1, '\n');
    if (!q) break;
    fprintf(f, ",%.*s", (int)(q - p - 1), p + 1);
    p = q;
  }
  fputc('\n', f);
}

int fe_listenMain(int argc, char **argv) {
  ListenArgs a;
  if (!parse_args(argc, argv, &a)) return usage();
  char err[FE_ERRLEN];
  int fd = fe_listenOpen(a.host, a.port, err, sizeof(err));
  if (fd < 0) { fprintf(stderr, "ferro listen: %s\n", err); return 1; }
  FILE *f = a.out ? fopen(a.out, "w") : stdout;
  if (!f) { fprintf(stderr, "ferro listen: cannot write '%s'\n", a.out); return 1; }
  printf("listening on %s:%d\n", a.host, fe_socketPort(fd));
  fflush(stdout);
  static unsigned char buf[65536];
  static double val[FE_STREAM_MAXCH];
  long long got = 0, lost = 0, disorder = 0, last = -1;
  int status = 0;
  for (;;) {
    long n = fe_streamRecv(fd, buf, sizeof(buf) - 1, a.timeout);
    if (n == 0) { fprintf(stderr, "ferro listen: no datagram for %g s\n", a.timeout); status = 1; break; }
    if (n < 0) { status = 1; break; }
    buf[n] = 0;
    uint64_t frame;
    double t, s;
    uint32_t nch;
    if (fe_streamDecode(buf, (size_t)n, &frame, &t, &s, &nch, val, FE_STREAM_MAXCH) == FE_OK) {
      if ((long long)frame < last) disorder++;
      else if ((long long)frame > last + 1) lost += (long long)frame - last - 1;
      if ((long long)frame > last) last = (long long)frame;
      got++;
      fprintf(f, "%llu,%.17g,%.17g", (unsigned long long)frame, t, s);
      for (uint32_t i = 0; i < nch; i++) fprintf(f, ",%.17g", val[i]);
      fputc('\n', f);
      if (a.frames > 0 && got >= a.frames) break;
    } else if (strncmp((char *)buf, "FERRO-CHANNELS ", 15) == 0) {
      write_header(f, (char *)buf);
    } else if (strncmp((char *)buf, "FERRO-END", 9) == 0) {
      break;
    } else {
      fprintf(stderr, "ferro listen: ignored a datagram of %ld bytes that is not a ferro stream\n", n);
    }
  }
  if (f != stdout) fclose(f);
  else fflush(f);
  printf("received %lld frames, %lld lost, %lld out of order\n", got, lost, disorder);
  return status;
}
