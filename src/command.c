/* Commands during a paced run (see command.h). A line holds "[@FRAME] name=value ..." ("speed" is
   the running speed, any other name a channel as sim:set takes it) or "stop"; each assignment is
   one command, parsed on arrival and applied at its frame. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "command.h"
#include "error.h"
#include "stream.h"

int fe_channelSet(feData *d, feChannel ch, double value) {
  if (ch.kind == FE_CH_QPOS) d->qpos[ch.index] = value;
  else if (ch.kind == FE_CH_QVEL) d->qvel[ch.index] = value;
  else if (ch.kind == FE_CH_TORQUE) d->ws_torque[ch.index] = value;
  else return FE_ERROR;
  return FE_OK;
}

int fe_commandsOpen(feCommands *c, const char *source, char *err, size_t errlen) {
  memset(c, 0, sizeof(*c));
  c->fd = -1;
  if (strcmp(source, "stdin") == 0) {
    c->fd = 0;
    return FE_OK;
  }
  if (strncmp(source, "udp:", 4) == 0) {
    char host[64] = "127.0.0.1";
    const char *p = source + 4, *colon = strrchr(p, ':');
    if (colon) {
      size_t n = (size_t)(colon - p);
      if (n >= sizeof(host)) return fe_fail(FE_ERROR, err, errlen, "commands: host in '%s' too long", source);
      memcpy(host, p, n);
      host[n] = 0;
      p = colon + 1;
    }
    char *end;
    long port = strtol(p, &end, 10);
    if (*p == 0 || *end != 0)
      return fe_fail(FE_ERROR, err, errlen, "commands: expected \"stdin\", \"udp:PORT\" or \"udp:HOST:PORT\", got '%s'", source);
    char e2[FE_ERRLEN];
    c->fd = fe_listenOpen(host, (int)port, e2, sizeof(e2));
    if (c->fd < 0) return fe_fail(FE_ERROR, err, errlen, "commands: %s", e2);
    c->udp = 1;
    return FE_OK;
  }
  return fe_fail(FE_ERROR, err, errlen, "commands: expected \"stdin\", \"udp:PORT\" or \"udp:HOST:PORT\", got '%s'", source);
}

void fe_commandsClose(feCommands *c) {
  if (c->udp && c->fd >= 0) close(c->fd);
  c->fd = -1;
}

static void log_entry(feCommands *c, long long frame, int accepted, const char *text, const char *why) {
  if (c->nlog < FE_CMD_LOG) {
    feCommandEntry *e = &c->log[c->nlog++];
    e->frame = frame;
    e->accepted = accepted;
    snprintf(e->text, sizeof(e->text), "%s", text);
    snprintf(e->why, sizeof(e->why), "%s", why);
  }
  c->total++;
  if (!c->quiet) fprintf(stderr, "ferro: frame %lld: %s '%s': %s\n", frame, accepted ? "accepted" : "rejected", text, why);
}

/* one assignment "name=value" (text), to apply at `at` (-1: next frame) */
static void queue_one(feCommands *c, const feModel *m, const feData *d, const char *tok, long long at, long long frame) {
  const char *eq = strchr(tok, '=');
  char name[FE_CMD_TEXT], why[FE_CMD_TEXT];
  if (!eq || eq == tok || (size_t)(eq - tok) >= sizeof(name)) {
    log_entry(c, frame, 0, tok, "expected name=value, @FRAME or stop");
    return;
  }
  memcpy(name, tok, (size_t)(eq - tok));
  name[eq - tok] = 0;
  char *end;
  double v = strtod(eq + 1, &end);
  if (eq[1] == 0 || *end != 0 || !isfinite(v)) {
    log_entry(c, frame, 0, tok, "the value must be a finite number");
    return;
  }
  feCommandPending p = { at, 0, { 0, 0 }, v, "" };
  snprintf(p.text, sizeof(p.text), "%s", tok);
  if (strcmp(name, "speed") == 0) {
    if (d->run.speed) { log_entry(c, frame, 0, tok, "the simulation follows a speed profile"); return; }
    p.speed = 1;
  } else {
    const char *unit;
    if (fe_channelParse(m, d, name, &p.ch, &unit) != FE_OK) {
      snprintf(why, sizeof(why), "unknown channel '%.60s'", name);
      log_entry(c, frame, 0, tok, why);
      return;
    }
    if (p.ch.kind != FE_CH_QPOS && p.ch.kind != FE_CH_QVEL && p.ch.kind != FE_CH_TORQUE) {
      snprintf(why, sizeof(why), "'%.40s' cannot be set (positions, velocities, axle torques can)", name);
      log_entry(c, frame, 0, tok, why);
      return;
    }
  }
  if (c->npending == FE_CMD_PENDING) { log_entry(c, frame, 0, tok, "too many commands waiting"); return; }
  c->pending[c->npending++] = p;
}

void fe_commandsLine(feCommands *c, const feModel *m, const feData *d, const char *line, long long frame) {
  char buf[1024];
  snprintf(buf, sizeof(buf), "%s", line);
  long long at = -1;
  for (char *save = NULL, *tok = strtok_r(buf, " \t\r\n", &save); tok; tok = strtok_r(NULL, " \t\r\n", &save)) {
    if (tok[0] == '#') break;
    if (tok[0] == '@') {
      char *end;
      at = strtoll(tok + 1, &end, 10);
      if (tok[1] == 0 || *end != 0 || at < 0) { log_entry(c, frame, 0, tok, "@FRAME needs a frame number >= 0"); return; }
      if (at < frame) { log_entry(c, frame, 0, line, "that frame has passed"); return; }
    } else if (strcmp(tok, "stop") == 0) {
      c->stop = 1;
      log_entry(c, frame, 1, tok, "the run stops at this frame");
    } else {
      queue_one(c, m, d, tok, at, frame);
    }
  }
}

static void apply_due(feCommands *c, feData *d, long long frame) {
  int keep = 0;
  char why[FE_CMD_TEXT];
  for (int i = 0; i < c->npending; i++) {
    feCommandPending *p = &c->pending[i];
    if (p->frame >= 0 && p->frame > frame) { c->pending[keep++] = *p; continue; }
    if (p->speed) {
      d->speed = p->value;
      snprintf(why, sizeof(why), "running speed %.6g m/s", p->value);
    } else {
      fe_channelSet(d, p->ch, p->value);
      snprintf(why, sizeof(why), "set to %.6g", p->value);
    }
    log_entry(c, frame, 1, p->text, why);
  }
  c->npending = keep;
}

/* whole lines of stdin that arrived; a partial line waits in c->line */
static void read_stdin(feCommands *c, const feModel *m, const feData *d, long long frame) {
  struct pollfd p = { c->fd, POLLIN, 0 };
  if (poll(&p, 1, 0) <= 0 || !(p.revents & (POLLIN | POLLHUP))) return;
  long r = (long)read(c->fd, c->line + c->nline, sizeof(c->line) - 1 - (size_t)c->nline);
  if (r <= 0) { c->fd = -1; return; }   // end of input: no more commands
  c->nline += (int)r;
  c->line[c->nline] = 0;
  char *start = c->line, *nl;
  while ((nl = strchr(start, '\n'))) {
    *nl = 0;
    fe_commandsLine(c, m, d, start, frame);
    start = nl + 1;
  }
  c->nline -= (int)(start - c->line);
  memmove(c->line, start, (size_t)c->nline);
  if (c->nline == (int)sizeof(c->line) - 1) {   // a line longer than the buffer
    c->line[c->nline] = 0;
    log_entry(c, frame, 0, c->line, "line too long");
    c->nline = 0;
  }
}

void fe_commandsPoll(feCommands *c, const feModel *m, feData *d, long long frame) {
  if (c->fd >= 0 && c->udp) {
    char buf[1024];
    long r;
    while ((r = (long)recv(c->fd, buf, sizeof(buf) - 1, MSG_DONTWAIT)) >= 0) {
      buf[r] = 0;
      for (char *save = NULL, *ln = strtok_r(buf, "\n", &save); ln; ln = strtok_r(NULL, "\n", &save))
        fe_commandsLine(c, m, d, ln, frame);
    }
  } else if (c->fd >= 0) {
    read_stdin(c, m, d, frame);
  }
  apply_due(c, d, frame);
}
