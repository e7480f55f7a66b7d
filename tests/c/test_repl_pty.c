/* Tests of the ferro program: the prompt driven through a pseudo-terminal (forkpty), and the command
   line modes through pipes. $FERRO names the binary (default ./ferro); every wait is bounded by poll()
   timeouts, so a broken prompt fails the test instead of hanging it. */
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "t.h"

#define WAIT_MS 4000  // longest wait for an expected output (sanitizer builds start slowly)

static const char *ferro_bin;  // $FERRO
static char tmpdir[64];        // HOME of the prompt sessions, and scripts
static const char *session_dir;  // working directory of the next session (NULL: this one)

/*---------------------------------------------------------------- helpers */

static double now_ms(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

static void sleep_ms(int ms) {
  struct timespec ts = {ms / 1000, (long)(ms % 1000) * 1000000L};
  nanosleep(&ts, NULL);
}

static void write_file(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  if (!f) return;
  fputs(text, f);
  fclose(f);
}

/* reads a whole file into buf (NUL-terminated); returns its length or -1 */
static long read_file(const char *path, char *buf, size_t size) {
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  size_t n = fread(buf, 1, size - 1, f);
  buf[n] = '\0';
  fclose(f);
  return (long)n;
}

static int count_of(const char *hay, const char *needle) {
  int n = 0;
  for (const char *p = strstr(hay, needle); p; p = strstr(p + 1, needle)) n++;
  return n;
}

/*---------------------------------------------------------------- a prompt session on a pty */

typedef struct {
  pid_t pid;
  int fd;             // pty master
  int closed;         // the child closed its side
  int esc;            // escape-sequence state of the cleaner
  char text[1 << 17]; // output with escape sequences, \r, \b and bells removed
  size_t ntext;
  size_t mark;        // expect() searches from here
} Session;

static Session sess;

/* drops the older half of the text when it is full (readline redraws long lines a lot) */
static void keep_tail(Session *s) {
  size_t shift = s->ntext / 2;
  memmove(s->text, s->text + shift, s->ntext - shift);
  s->ntext -= shift;
  s->mark = s->mark > shift ? s->mark - shift : 0;
}

/* appends output to text, dropping terminal control sequences so tests see plain lines */
static void clean_append(Session *s, const char *p, size_t n) {
  for (size_t i = 0; i < n; i++) {
    unsigned char c = (unsigned char)p[i];
    if (s->esc == 1) {  // after ESC
      s->esc = c == '[' ? 2 : c == ']' ? 3 : 0;
      continue;
    }
    if (s->esc == 2) {  // CSI: parameters until a final byte
      if (c >= 0x40 && c <= 0x7e) s->esc = 0;
      continue;
    }
    if (s->esc == 3) {  // OSC: until BEL or ESC
      if (c == 7) s->esc = 0;
      if (c == 27) s->esc = 1;
      continue;
    }
    if (c == 27) { s->esc = 1; continue; }
    if (c < 32 && c != '\n' && c != '\t') continue;
    if (s->ntext + 1 >= sizeof(s->text)) keep_tail(s);
    s->text[s->ntext++] = (char)c;
  }
  s->text[s->ntext] = '\0';
}

/* reads what the child wrote, waiting at most timeout_ms for something */
static void pump(Session *s, int timeout_ms) {
  if (s->closed) return;
  struct pollfd pf = {s->fd, POLLIN, 0};
  if (poll(&pf, 1, timeout_ms) <= 0) return;
  char buf[4096];
  for (;;) {
    ssize_t n = read(s->fd, buf, sizeof(buf));
    if (n > 0) { clean_append(s, buf, (size_t)n); continue; }
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) return;
    s->closed = 1;  // EOF or EIO: the child is gone
    return;
  }
}

/* waits until needle appears after the mark; moves the mark past it, but not past a final newline,
   so that a prompt after it is still at the start of a line */
static int expect(Session *s, const char *needle, int timeout_ms) {
  double end = now_ms() + timeout_ms;
  for (;;) {
    char *hit = strstr(s->text + s->mark, needle);
    if (hit) {
      size_t len = strlen(needle);
      s->mark = (size_t)(hit - s->text) + len - (len > 0 && needle[len - 1] == '\n');
      return 1;
    }
    double left = end - now_ms();
    if (left <= 0 || s->closed) break;
    pump(s, left < 50 ? (int)left + 1 : 50);
  }
  size_t from = s->ntext > 300 ? s->ntext - 300 : 0;
  printf("#   expected \"%s\"; output ends with:\n#   ", needle);
  for (const char *p = s->text + (from > s->mark ? from : s->mark); *p; p++) {
    if (*p == '\n') printf("\\n\n#   ");
    else putchar(*p);
  }
  printf("\n");
  return 0;
}

/* types keys, reading the echo meanwhile so neither side blocks on a full pty */
static void type_keys(Session *s, const char *keys) {
  size_t n = strlen(keys), done = 0;
  double end = now_ms() + WAIT_MS;
  while (done < n && now_ms() < end && !s->closed) {
    ssize_t w = write(s->fd, keys + done, n - done > 256 ? 256 : n - done);
    if (w > 0) done += (size_t)w;
    pump(s, w > 0 ? 0 : 10);
  }
}

/* the prompt appears at the start of a line */
static int expect_prompt(Session *s) {
  return expect(s, "\n> ", WAIT_MS);
}

/* starts ferro with args on a pty; home NULL unsets HOME */
static int session_start(Session *s, const char *home, const char *arg1, const char *arg2) {
  memset(s, 0, sizeof(*s));
  struct winsize ws = {50, 200, 0, 0};
  s->pid = forkpty(&s->fd, NULL, NULL, &ws);
  if (s->pid < 0) return 0;
  if (s->pid == 0) {
    if (home) setenv("HOME", home, 1);
    else unsetenv("HOME");
    setenv("TERM", "dumb", 1);
    setenv("INPUTRC", "/dev/null", 1);
    unsetenv("FERRO_INIT");
    if (session_dir) {   // the models folder and the binary stay found from another folder
      static char models[4096], bin[4096];
      if (getcwd(models, sizeof(models) - 8)) strcat(models, "/models");
      setenv("FERRO_MODELS", models, 1);
      if (realpath(ferro_bin, bin)) ferro_bin = bin;
      if (chdir(session_dir) != 0) _exit(126);
    }
    execlp(ferro_bin, ferro_bin, arg1, arg2, (char *)NULL);
    _exit(127);
  }
  fcntl(s->fd, F_SETFL, fcntl(s->fd, F_GETFL) | O_NONBLOCK);
  return 1;
}

/* waits for the child to exit (killing it after timeout_ms); returns its exit status or -1 */
static int session_end(Session *s, int timeout_ms) {
  double end = now_ms() + timeout_ms;
  int st = 0;
  pid_t r;
  while ((r = waitpid(s->pid, &st, WNOHANG)) == 0 && now_ms() < end) pump(s, 20);
  if (r == 0) {
    kill(s->pid, SIGKILL);
    waitpid(s->pid, &st, 0);
    close(s->fd);
    return -1;
  }
  pump(s, 0);
  close(s->fd);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/*---------------------------------------------------------------- the prompt */

static void test_prompt_session(void) {
  Session *s = &sess;
  CHECK(session_start(s, tmpdir, NULL, NULL));
  CHECK(expect_prompt(s));

  type_keys(s, "1+2\n");  // expressions print
  CHECK(expect(s, "\n3\n", WAIT_MS) && expect_prompt(s));
  type_keys(s, "1+2\n");  // the same line again: one history entry
  CHECK(expect(s, "\n3\n", WAIT_MS) && expect_prompt(s));
  type_keys(s, "\n");     // empty line
  CHECK(expect_prompt(s));

  type_keys(s, "for i=1,3 do\n");  // a statement over three lines
  CHECK(expect(s, "\n>> ", WAIT_MS));
  type_keys(s, "print(i*10)\n");
  CHECK(expect(s, "\n>> ", WAIT_MS));
  type_keys(s, "end\n");
  CHECK(expect(s, "\n10\n20\n30\n", WAIT_MS) && expect_prompt(s));

  type_keys(s, "{b=2, a=1, c={1,2}}\n");  // sorted keys
  CHECK(expect(s, "\n{ a = 1, b = 2, c = { 1, 2 } }\n", WAIT_MS) && expect_prompt(s));
  type_keys(s, "'x', 2.5, nil\n");  // several results
  CHECK(expect(s, "\n\"x\"\t2.5\tnil\n", WAIT_MS) && expect_prompt(s));

  type_keys(s, "abcdef_long = 4242\n");  // completion of a global
  CHECK(expect_prompt(s));
  type_keys(s, "abcd\t\n");
  CHECK(expect(s, "\n4242\n", WAIT_MS) && expect_prompt(s));
  type_keys(s, "string.form\t(\"<%d>\", 231)\n");  // of a field
  CHECK(expect(s, "\n\"<231>\"\n", WAIT_MS) && expect_prompt(s));
  type_keys(s, "s = 'hello'\n");  // of a method, through the string metatable's __index
  CHECK(expect_prompt(s));
  type_keys(s, "s:up\t()\n");
  CHECK(expect(s, "\n\"HELLO\"\n", WAIT_MS) && expect_prompt(s));
  type_keys(s, "io.stdout:wri\t('<ud>\\n')\n");  // of a userdata's method
  CHECK(expect(s, "\n<ud>\nfile (", WAIT_MS) && expect_prompt(s));
  type_keys(s, "hits = 0; obj = setmetatable({}, {__index = function() hits = hits + 1 end})\n");
  CHECK(expect_prompt(s));
  type_keys(s, "obj.zz\t\x15hits\n");  // completion never calls __index functions (^U clears)
  CHECK(expect(s, "\n0\n", WAIT_MS) && expect_prompt(s));

  type_keys(s, "local function f() error('boom') end f()\n");  // errors keep the prompt
  CHECK(expect(s, "boom", WAIT_MS));
  CHECK(expect(s, "stack traceback:", WAIT_MS));
  CHECK(expect_prompt(s));
  type_keys(s, "1+1\n");
  CHECK(expect(s, "\n2\n", WAIT_MS) && expect_prompt(s));

  type_keys(s, "while true do end\n");  // Ctrl-C stops a running loop
  CHECK(expect(s, "while true do end\n", WAIT_MS));
  sleep_ms(300);
  double t0 = now_ms();
  type_keys(s, "\x03");
  CHECK(expect(s, "interrupted!", 1000));
  CHECK(expect_prompt(s));
  CHECK(now_ms() - t0 < 1000);
  type_keys(s, "7*6\n");
  CHECK(expect(s, "\n42\n", WAIT_MS) && expect_prompt(s));

  type_keys(s, "half_typed_garbage");  // Ctrl-C at the prompt clears the line
  CHECK(expect(s, "half_typed_garbage", WAIT_MS));
  sleep_ms(100);
  type_keys(s, "\x03");
  CHECK(expect_prompt(s));
  type_keys(s, "40+3\n");
  CHECK(expect(s, "\n43\n", WAIT_MS) && expect_prompt(s));
  type_keys(s, "if true then\n");  // and drops a statement in progress
  CHECK(expect(s, "\n>> ", WAIT_MS));
  sleep_ms(100);
  type_keys(s, "\x03");
  CHECK(expect_prompt(s));
  type_keys(s, "5*5\n");
  CHECK(expect(s, "\n25\n", WAIT_MS) && expect_prompt(s));

  char line[2048] = "1";  // a long line (readline redraws it at each key on a dumb terminal)
  for (int i = 0; i < 700; i++) strcat(line, "+1");
  strcat(line, "\n");
  type_keys(s, line);
  CHECK(expect(s, "\n701\n", WAIT_MS) && expect_prompt(s));

  type_keys(s, "'last' .. 'entry'\n");
  CHECK(expect(s, "\n\"lastentry\"\n", WAIT_MS) && expect_prompt(s));
  type_keys(s, "\x04");  // Ctrl-D leaves
  CHECK(session_end(s, WAIT_MS) == 0);
}

/* a long simulation at the prompt: progress line, Ctrl-C stops the C time loop within a fraction of
   a second with the output flushed and the state kept, and the prompt is back */
static void test_simulation_interrupt(void) {
  Session *s = &sess;
  char csv[128];
  snprintf(csv, sizeof(csv), "%s/sim.csv", tmpdir);
  CHECK(session_start(s, tmpdir, NULL, NULL));
  CHECK(expect_prompt(s));
  type_keys(s, "v = ferro.vehicle{} car = v:carbody{ mass = 1000, inertia = {1, 1, 1}, h = 1 } "
               "v:connect(v.track, car, ferro.spring{ k = {1e5, 1e5, 1e6}, c = {1e3, 1e3, 1e3} })\n");
  CHECK(expect_prompt(s));
  char line[512];
  snprintf(line, sizeof(line), "sim = ferro.simulation{ vehicle = v, speed = 10 } "
           "sim:record{ file = '%s', rate = 1 } sim:run{ time = 1e6 }\n", csv);
  type_keys(s, line);
  CHECK(expect(s, "real time", 3000));               // the progress line
  double t0 = now_ms();
  type_keys(s, "\x03");
  CHECK(expect(s, "interrupted at t = ", 1000));
  CHECK(expect_prompt(s));
  CHECK(now_ms() - t0 < 1000);
  type_keys(s, "print(sim.time > 0, sim.stats.steps > 0)\n");
  CHECK(expect(s, "true\ttrue", WAIT_MS) && expect_prompt(s));
  type_keys(s, "print(sim:run{ time = 0.01 }.steps)\n");  // the state is kept: runs on
  CHECK(expect(s, "\n40\n", WAIT_MS) && expect_prompt(s));
  FILE *f = fopen(csv, "r");                        // flushed, whole rows only
  int last = -1;
  if (f && fseek(f, -1, SEEK_END) == 0) last = fgetc(f);
  if (f) fclose(f);
  CHECK(last == '\n');
  type_keys(s, "os.exit(0)\n");
  CHECK(session_end(s, 3000) == 0);
}

static void test_history_file(void) {
  static char hist[1 << 16];
  char path[128];
  snprintf(path, sizeof(path), "%s/.ferro_history", tmpdir);
  CHECK(read_file(path, hist, sizeof(hist)) > 0);
  CHECK(strstr(hist, "abcdef_long = 4242") != NULL);
  CHECK(strstr(hist, "for i=1,3 do\nprint(i*10)\nend") != NULL);
  CHECK(count_of(hist, "\n1+2\n") == 1);  // no consecutive duplicates
  CHECK(strstr(hist, "half_typed_garbage") == NULL);
}

/* a second session: history comes back, -i runs a script first and keeps its globals */
static void test_interactive_script(void) {
  Session *s = &sess;
  char script[128];
  snprintf(script, sizeof(script), "%s/setup.lua", tmpdir);
  write_file(script, "from_script = 99\n");
  CHECK(session_start(s, tmpdir, "-i", script));
  CHECK(expect_prompt(s));
  type_keys(s, "\x10\n");  // Ctrl-P: the last entry of the previous session
  CHECK(expect(s, "\n\"lastentry\"\n", WAIT_MS) && expect_prompt(s));
  type_keys(s, "from_script\n");
  CHECK(expect(s, "\n99\n", WAIT_MS) && expect_prompt(s));
  type_keys(s, "for i=1,2 do\n");  // end of input inside a statement: reported, prompt back
  CHECK(expect(s, "\n>> ", WAIT_MS));
  type_keys(s, "\x04");
  CHECK(expect(s, "\nstdin:1: 'end' expected near <eof>\n", WAIT_MS) && expect_prompt(s));
  type_keys(s, "os.exit(0)\n");  // leaving through os.exit still saves the history
  CHECK(session_end(s, WAIT_MS) == 0);
  static char hist[1 << 16];
  char path[128];
  snprintf(path, sizeof(path), "%s/.ferro_history", tmpdir);
  CHECK(read_file(path, hist, sizeof(hist)) > 0 && strstr(hist, "\nfrom_script\n") != NULL);
  CHECK(strstr(hist, "\nabcdef_long = 4242\n") != NULL);  // appended to the first session's
}

/* without $HOME: no history file, the prompt works */
static void test_no_home(void) {
  Session *s = &sess;
  CHECK(session_start(s, NULL, NULL, NULL));
  CHECK(expect_prompt(s));
  type_keys(s, "2^10\n");
  CHECK(expect(s, "\n1024.0\n", WAIT_MS) && expect_prompt(s));
  type_keys(s, "\x04");
  CHECK(session_end(s, WAIT_MS) == 0);
}

/* the README's session at the prompt, typed as printed: each line gives its prompt back (">> " where
   the README continues a statement) and no error; run in a folder of its own (it writes run.csv) */
static void test_readme_session(void) {
  static char readme[1 << 16];
  char dir[128];
  CHECK(read_file("README.md", readme, sizeof(readme)) > 0);
  char *start = strstr(readme, "## A first what-if at the prompt"), *end = NULL;
  if (start) start = strstr(start, "```\n");
  if (start) end = strstr(start += 4, "```");
  CHECK(start && end);
  if (!start || !end) return;
  *end = '\0';
  snprintf(dir, sizeof(dir), "%s/readme", tmpdir);
  mkdir(dir, 0700);
  Session *s = &sess;
  session_dir = dir;
  CHECK(session_start(s, NULL, NULL, NULL));
  session_dir = NULL;
  CHECK(expect_prompt(s));
  int lines = 0;
  for (char *line = start, *next; *line; line = next) {
    char *nl = strchr(line, '\n');
    next = nl ? nl + 1 : line + strlen(line);
    if (nl) *nl = '\0';
    int cont = !strncmp(line, ">> ", 3);
    if (!cont && strncmp(line, "> ", 2)) continue;    // "$ ./ferro" and output lines
    char keys[1024];
    snprintf(keys, sizeof(keys), "%s\n", line + (cont ? 3 : 2));
    size_t from = s->mark;
    type_keys(s, keys);
    int more = !strncmp(next, ">> ", 3);              // the README goes on with this statement
    int ok = expect(s, more ? "\n>> " : "\n> ", 60000);
    char *out = s->text + (from < s->mark ? from : s->mark), saved = s->text[s->mark];
    s->text[s->mark] = '\0';
    int clean = !strstr(out, "stdin:") && !strstr(out, "stack traceback");
    if (!clean) printf("#   README line \"%s\" gave:\n#   %s\n", line, out);
    s->text[s->mark] = saved;
    CHECK(ok && clean);
    lines++;
  }
  CHECK(lines >= 10);
  type_keys(s, "os.exit(0)\n");
  CHECK(session_end(s, WAIT_MS) == 0);
  char csv[160];
  snprintf(csv, sizeof(csv), "%s/run.csv", dir);
  unlink(csv);
  rmdir(dir);
}

/* discovery at the prompt: channel names completed inside sim:get(" and record{ channels = { ",
   absolute file names inside strings, an error naming the user's line (not the library's), the
   unknown-channel message listing the valid forms, help() and help(obj), sim:channels() */
static void test_discovery(void) {
  Session *s = &sess;
  char keys[512], path[160];
  snprintf(path, sizeof(path), "%s/abs_unique_name.txt", tmpdir);
  write_file(path, "x");
  CHECK(session_start(s, NULL, NULL, NULL));
  CHECK(expect_prompt(s));
  type_keys(s, "v = ferro.vehicle{name='c'}; b = v:carbody{mass=1000, inertia={1,1,1}, h=1}; "
               "v:connect(v.track, b, ferro.spring{k={1e6,1e6,1e6}}); sim = ferro.simulation{vehicle=v}\n");
  CHECK(expect_prompt(s));
  type_keys(s, "sim:get(\"1.ddc\t)\n");   // the one channel starting so, and the closing quote
  CHECK(expect(s, "sim:get(\"1.ddchi\")", WAIT_MS) && expect(s, "\n0.0\n", WAIT_MS) && expect_prompt(s));
  snprintf(keys, sizeof(keys), "sim:record{ file = '%s/disc.csv', rate = 10, channels = { \"1.z\", \"1.dps\t } }\n",
           tmpdir);
  type_keys(s, keys);
  CHECK(expect_prompt(s));
  type_keys(s, "sim.recording.channels[4]\n");
  CHECK(expect(s, "\n\"1.dpsi\"\n", WAIT_MS) && expect_prompt(s));
  type_keys(s, "sim:close_record()\n");
  CHECK(expect_prompt(s));
  snprintf(keys, sizeof(keys), "io.open(\"%s/abs_uniq\t):close()\n", tmpdir);   // an absolute file name
  type_keys(s, keys);
  CHECK(expect(s, "abs_unique_name.txt\"", WAIT_MS) && expect(s, "\ntrue\n", WAIT_MS) && expect_prompt(s));
  type_keys(s, "sim:get(\"1.zz\")\n");   // the user's line is named, and the valid forms listed
  CHECK(expect(s, "\nstdin:1: get: unknown channel '1.zz' (expected time, s, <body>.<x|y|z|phi|chi|psi>", WAIT_MS));
  CHECK(expect(s, "<body>.dd<dof> (acceleration), <body>.<ax|ay|az>", WAIT_MS));
  CHECK(expect(s, "<connection>.<dx|dy|dz|dphi|dchi|dpsi> (displacement)", WAIT_MS));
  CHECK(expect(s, "sim:channels() lists them all)\n", WAIT_MS) && expect_prompt(s));
  type_keys(s, "help()\n");
  CHECK(expect(s, "help(obj) lists the methods and fields", WAIT_MS) && expect_prompt(s));
  type_keys(s, "help(sim)\n");
  CHECK(expect(s, "\nferro.Simulation: ", WAIT_MS) && expect(s, "\n  :channels ", WAIT_MS));
  CHECK(expect(s, "sim:channels([pattern]) -> every channel with its unit\n", WAIT_MS));
  CHECK(expect(s, "\n  .dt ", WAIT_MS) && expect(s, "0.00025  -- time step [s]\n", WAIT_MS) && expect_prompt(s));
  type_keys(s, "sim:channels('^1%.dd')\n");
  CHECK(expect(s, "\n1.ddx    [m/s2]\n", WAIT_MS) && expect(s, "\n1.ddpsi  [rad/s2]\n", WAIT_MS) && expect_prompt(s));
  type_keys(s, "\x04");
  CHECK(session_end(s, WAIT_MS) == 0);
  unlink(path);
  snprintf(path, sizeof(path), "%s/disc.csv", tmpdir);
  unlink(path);
  snprintf(path, sizeof(path), "%s/disc.csv.meta.json", tmpdir);
  unlink(path);
}

/*---------------------------------------------------------------- the command line, through pipes */

typedef struct {
  char out[8192], err[8192];
  int status;  // exit status, -1 if killed or not run
} Result;

static Result res;

static void drain(int fd, char *buf, size_t *n, size_t size, int *open) {
  ssize_t r = read(fd, buf + *n, size - 1 - *n);
  if (r > 0) *n += (size_t)r;
  else *open = 0;
  buf[*n] = '\0';
}

/* runs ferro with argv (NULL-terminated, without the program), input on stdin, env NAME=value
   (or NULL); output into res */
static void run(const char *const *args, const char *input, const char *env) {
  int in[2], out[2], err[2];
  memset(&res, 0, sizeof(res));
  res.status = -1;
  if (pipe(in) || pipe(out) || pipe(err)) return;
  pid_t pid = fork();
  if (pid == 0) {
    dup2(in[0], 0); dup2(out[1], 1); dup2(err[1], 2);
    close(in[0]); close(in[1]); close(out[0]); close(out[1]); close(err[0]); close(err[1]);
    const char *argv[16] = {ferro_bin};
    for (int i = 0; args[i] && i < 14; i++) argv[i + 1] = args[i];
    unsetenv("FERRO_INIT");
    if (env) putenv((char *)env);
    execvp(ferro_bin, (char *const *)argv);
    _exit(127);
  }
  close(in[0]); close(out[1]); close(err[1]);
  if (input && write(in[1], input, strlen(input)) < 0) perror("write");
  close(in[1]);
  size_t nout = 0, nerr = 0;
  int oopen = 1, eopen = 1;
  double end = now_ms() + WAIT_MS;
  while ((oopen || eopen) && now_ms() < end) {
    struct pollfd pf[2] = {{oopen ? out[0] : -1, POLLIN, 0}, {eopen ? err[0] : -1, POLLIN, 0}};
    if (poll(pf, 2, 50) <= 0) continue;
    if (pf[0].revents) drain(out[0], res.out, &nout, sizeof(res.out), &oopen);
    if (pf[1].revents) drain(err[0], res.err, &nerr, sizeof(res.err), &eopen);
  }
  close(out[0]); close(err[0]);
  int st;
  if (oopen || eopen) kill(pid, SIGKILL);
  waitpid(pid, &st, 0);
  if (WIFEXITED(st)) res.status = WEXITSTATUS(st);
}

/* FERRO_VERSION as written in src/lua_ferro.h (the tests run from the repository root) */
static int header_version(char *v, size_t size) {
  static char h[1 << 14];
  if (read_file("src/lua_ferro.h", h, sizeof(h)) < 0) return 0;
  const char *p = strstr(h, "#define FERRO_VERSION \"");
  if (!p) return 0;
  p += strlen("#define FERRO_VERSION \"");
  size_t n = strcspn(p, "\"");
  if (n + 1 > size) return 0;
  memcpy(v, p, n);
  v[n] = '\0';
  return 1;
}

static void test_execute(void) {
  run((const char *[]){"-e", "print(1+1)", NULL}, NULL, NULL);
  CHECK(res.status == 0 && strcmp(res.out, "2\n") == 0);
  run((const char *[]){"-e", "x = 20", "-e", "print(x + 1)", NULL}, NULL, NULL);
  CHECK(res.status == 0 && strcmp(res.out, "21\n") == 0);
  run((const char *[]){"-e", "print(ferro.pretty({b = 1, a = {2}}))", NULL}, NULL, NULL);
  CHECK(res.status == 0 && strcmp(res.out, "{ a = { 2 }, b = 1 }\n") == 0);
  run((const char *[]){"-e", "x =", NULL}, NULL, NULL);
  CHECK(res.status == 1 && strstr(res.err, "ferro: ") != NULL);
  run((const char *[]){"-e", "error({})", NULL}, NULL, NULL);
  CHECK(res.status == 1 && strstr(res.err, "ferro: (error object is a table value)") != NULL);
  run((const char *[]){"-e", "print(x)", NULL}, NULL, "FERRO_INIT=x = 5");
  CHECK(res.status == 0 && strcmp(res.out, "5\n") == 0);
}

static void test_options(void) {
  char version[64], want[96];
  CHECK(header_version(version, sizeof(version)));
  snprintf(want, sizeof(want), "ferro %s", version);
  run((const char *[]){"--version", NULL}, NULL, NULL);
  CHECK(res.status == 0 && strncmp(res.out, want, strlen(want)) == 0);
  run((const char *[]){"--help", NULL}, NULL, NULL);
  CHECK(res.status == 0 && strstr(res.out, "usage: ferro") != NULL);
  run((const char *[]){"-x", NULL}, NULL, NULL);
  CHECK(res.status == 1 && strstr(res.err, "unrecognized option '-x'") != NULL);
  run((const char *[]){"-e", NULL}, NULL, NULL);
  CHECK(res.status == 1 && strstr(res.err, "needs argument") != NULL);
}

static void test_scripts(void) {
  char script[128], bad[128];
  snprintf(script, sizeof(script), "%s/args.lua", tmpdir);
  write_file(script, "print(arg[0] ~= nil, arg[1], arg[2], select('#', ...), ...)\n");
  run((const char *[]){script, "a", "b", NULL}, NULL, NULL);
  CHECK(res.status == 0 && strcmp(res.out, "true\ta\tb\t2\ta\tb\n") == 0);
  snprintf(bad, sizeof(bad), "%s/bad.lua", tmpdir);
  write_file(bad, "local function f() error('kaput') end\nf()\n");
  run((const char *[]){bad, NULL}, NULL, NULL);
  CHECK(res.status == 1);
  CHECK(strstr(res.err, "ferro: ") != NULL && strstr(res.err, "kaput") != NULL);
  CHECK(strstr(res.err, "stack traceback:") != NULL);
  run((const char *[]){"/nonexistent/x.lua", NULL}, NULL, NULL);
  CHECK(res.status == 1 && strstr(res.err, "cannot open") != NULL);
}

static void test_stdin(void) {
  run((const char *[]){NULL}, "print(6*7)\n", NULL);  // stdin not a terminal: runs it
  CHECK(res.status == 0 && strcmp(res.out, "42\n") == 0);
  run((const char *[]){"-", "x", NULL}, "print(arg[1], ...)\n", NULL);
  CHECK(res.status == 0 && strcmp(res.out, "x\tx\n") == 0);
  run((const char *[]){NULL}, "error('from stdin')\n", NULL);
  CHECK(res.status == 1 && strstr(res.err, "from stdin") != NULL);
}

/*---------------------------------------------------------------- */

static void remove_tmpdir(void) {
  const char *files[] = {".ferro_history", "setup.lua", "args.lua", "bad.lua"};
  char path[128];
  for (size_t i = 0; i < sizeof(files) / sizeof(files[0]); i++) {
    snprintf(path, sizeof(path), "%s/%s", tmpdir, files[i]);
    unlink(path);
  }
  rmdir(tmpdir);
}

int main(void) {
  ferro_bin = getenv("FERRO");
  if (!ferro_bin || !*ferro_bin) ferro_bin = "./ferro";
  strcpy(tmpdir, "/tmp/ferro-repl-XXXXXX");
  if (!mkdtemp(tmpdir)) {
    perror("mkdtemp");
    return 1;
  }
  signal(SIGPIPE, SIG_IGN);
  setvbuf(stdout, NULL, _IOLBF, 0);
  T_RUN(test_execute);
  T_RUN(test_options);
  T_RUN(test_scripts);
  T_RUN(test_stdin);
  T_RUN(test_prompt_session);
  T_RUN(test_history_file);
  T_RUN(test_interactive_script);
  T_RUN(test_no_home);
  T_RUN(test_simulation_interrupt);
  T_RUN(test_readme_session);
  T_RUN(test_discovery);
  remove_tmpdir();
  return t_done();
}
