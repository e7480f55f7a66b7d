/* The interactive prompt of ferro: lua.c's input logic (try `return <line>`, keep reading while the
   parser stops at `<eof>`) on readline's callback interface, with history, completion by table lookup
   only, results printed through ferro.pretty, and the Ctrl-C handling shared with main.c. */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/select.h>
#include <unistd.h>

#include <readline/history.h>
#include <readline/readline.h>

#include <lauxlib.h>
#include <lua.h>

#include "interrupt.h"
#include "repl.h"

#define HISTORY_MAX  1000   // entries kept in ~/.ferro_history
#define LOOKUP_DEPTH 32     // __index tables followed at most, against loops

/*---------------------------------------------------------------- running a chunk (as lua.c) */

static lua_State *chunkL;  // state running a chunk, for the SIGINT handler

/* debug hook set by the SIGINT handler: stops Lua code at its next event */
static void stop_hook(lua_State *L, lua_Debug *ar) {
  (void)ar;
  lua_sethook(L, NULL, 0, 0);
  luaL_error(L, "interrupted!");
}

/* SIGINT while a chunk runs: a running C time loop polls fe_interrupt and stops cleanly (its binding
   raises the error that says where it stopped); Lua code meets the hook. A second Ctrl-C takes the
   default action (lua.c's laction) */
static void on_chunk_sigint(int sig) {
  signal(sig, SIG_DFL);
  fe_interrupt = 1;
  if (!fe_running)
    lua_sethook(chunkL, stop_hook, LUA_MASKCALL | LUA_MASKRET | LUA_MASKLINE | LUA_MASKCOUNT, 1);
}

/* message handler: appends a traceback to the error message (lua.c's msghandler) */
static int msghandler(lua_State *L) {
  const char *msg = lua_tostring(L, 1);
  if (msg == NULL) {
    if (luaL_callmeta(L, 1, "__tostring") && lua_type(L, -1) == LUA_TSTRING) return 1;
    msg = lua_pushfstring(L, "(error object is a %s value)", luaL_typename(L, 1));
  }
  luaL_traceback(L, L, msg, 1);
  return 1;
}

int fe_replDocall(lua_State *L, int narg, int nres) {
  int base = lua_gettop(L) - narg;
  struct sigaction act, old;
  memset(&act, 0, sizeof(act));
  act.sa_handler = on_chunk_sigint;
  sigemptyset(&act.sa_mask);
  lua_pushcfunction(L, msghandler);
  lua_insert(L, base);
  chunkL = L;
  fe_interrupt = 0;
  sigaction(SIGINT, &act, &old);
  int status = lua_pcall(L, narg, nres, base);
  sigaction(SIGINT, &old, NULL);
  if (lua_gethook(L) == stop_hook) lua_sethook(L, NULL, 0, 0);  // Ctrl-C came after the last event
  lua_remove(L, base);
  return status;
}

int fe_replReport(lua_State *L, const char *progname, int status) {
  if (status == LUA_OK) return status;
  const char *msg = lua_tostring(L, -1);
  if (msg == NULL) msg = "(error object is not a string)";
  fflush(stdout);
  if (progname) fprintf(stderr, "%s: ", progname);
  fprintf(stderr, "%s\n", msg);
  fflush(stderr);
  lua_pop(L, 1);
  return status;
}

/*---------------------------------------------------------------- reading one line */

enum { LINE_OK, LINE_EOF, LINE_CANCEL };

static volatile sig_atomic_t prompt_sigint, prompt_sigwinch;  // set by on_prompt_signal
static char *line_read;  // line handed over by readline (malloc'd), NULL at end of input
static int line_done;    // set when readline has handed over a line or end of input

static void on_prompt_signal(int sig) {
  if (sig == SIGINT) prompt_sigint = 1;
  else prompt_sigwinch = 1;
}

/* readline's line handler: keeps the line and leaves the callback mode */
static void on_line(char *line) {
  rl_callback_handler_remove();
  line_read = line;
  line_done = 1;
}

/* Ctrl-C at the prompt: forget the half-typed line and move to a fresh one */
static void cancel_line(void) {
  rl_callback_sigcleanup();
  rl_free_line_state();
  rl_replace_line("", 0);
  rl_callback_handler_remove();
  fputc('\n', rl_outstream ? rl_outstream : stdout);
  fflush(rl_outstream ? rl_outstream : stdout);
}

/* feeds readline the characters of stdin until a line is complete; signals are only delivered inside
   pselect, so a Ctrl-C is never lost between the check and the wait */
static int wait_for_line(const sigset_t *wait_mask) {
  int fd = fileno(rl_instream ? rl_instream : stdin);
  while (!line_done) {
    fd_set fds;
    FD_ZERO(&fds);
    FD_SET(fd, &fds);
    int n = pselect(fd + 1, &fds, NULL, NULL, NULL, wait_mask);
    if (prompt_sigint) {
      prompt_sigint = 0;
      cancel_line();
      return LINE_CANCEL;
    }
    if (prompt_sigwinch) {
      prompt_sigwinch = 0;
      rl_resize_terminal();
    }
    if (n < 0 && errno != EINTR) {
      rl_callback_handler_remove();
      return LINE_EOF;
    }
    if (n > 0) rl_callback_read_char();
  }
  return line_read ? LINE_OK : LINE_EOF;
}

/* shows prompt and reads one line into *line (to free), or reports end of input or Ctrl-C */
static int prompt_read(const char *prompt, char **line) {
  sigset_t block, saved, wait_mask;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGWINCH);
  sigprocmask(SIG_BLOCK, &block, &saved);
  wait_mask = saved;
  sigdelset(&wait_mask, SIGINT);
  sigdelset(&wait_mask, SIGWINCH);
  prompt_sigint = 0;
  line_done = 0;
  line_read = NULL;
  fflush(stdout);
  fflush(stderr);
  rl_callback_handler_install(prompt, on_line);
  int status = wait_for_line(&wait_mask);
  sigprocmask(SIG_SETMASK, &saved, NULL);
  *line = line_read;
  line_read = NULL;
  return status;
}

/*---------------------------------------------------------------- history */

static char history_path[4096];  // ~/.ferro_history, empty when $HOME is unset
static int history_added;        // entries added in this session

/* adds a statement to the history unless empty or equal to the previous entry */
static void history_add(const char *chunk) {
  if (chunk[0] == '\0') return;
  HIST_ENTRY *last = history_get(history_base + history_length - 1);
  if (last && strcmp(last->line, chunk) == 0) return;
  add_history(chunk);
  history_added++;
}

/* appends this session's entries to the file (so parallel sessions keep theirs), then truncates it;
   runs at the end of the prompt and, through atexit, when a chunk calls os.exit */
static void history_save(void) {
  if (history_path[0] == '\0' || history_added == 0) return;
  int n = history_added < history_length ? history_added : history_length;
  if (access(history_path, F_OK) == 0) append_history(n, history_path);
  else write_history(history_path);
  history_truncate_file(history_path, HISTORY_MAX);
  history_added = 0;
}

static void history_open(void) {
  const char *home = getenv("HOME");
  using_history();
  stifle_history(HISTORY_MAX);
  history_comment_char = '#';      // entries get a timestamp "#<time>"...
  history_write_timestamps = 1;    // ...written on a line before each entry, which...
  history_multiline_entries = 1;   // ...lets multi-line statements come back as one entry
  history_path[0] = '\0';
  if (home == NULL || home[0] == '\0') return;
  int n = snprintf(history_path, sizeof(history_path), "%s/.ferro_history", home);
  if (n < 0 || n >= (int)sizeof(history_path)) {
    history_path[0] = '\0';
    return;
  }
  read_history(history_path);
  static int registered;
  if (!registered) registered = atexit(history_save) == 0;
}

/*---------------------------------------------------------------- completion (lookups only) */

static lua_State *completeL;  // state whose globals are completed

static const char *const keywords[] = {
  "and", "break", "do", "else", "elseif", "end", "false", "for", "function", "goto", "if", "in",
  "local", "nil", "not", "or", "repeat", "return", "then", "true", "until", "while", NULL};

static int is_identifier(const char *s, size_t n) {
  if (n == 0 || !(s[0] == '_' || (s[0] >= 'a' && s[0] <= 'z') || (s[0] >= 'A' && s[0] <= 'Z')))
    return 0;
  for (size_t i = 1; i < n; i++) {
    char c = s[i];
    if (!(c == '_' || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9')))
      return 0;
  }
  return 1;
}

/* pushes the __index table of the metatable of the value at idx and returns 1; or pushes nothing */
static int push_index_table(lua_State *L, int idx) {
  if (!lua_getmetatable(L, idx)) return 0;
  lua_pushliteral(L, "__index");
  if (lua_rawget(L, -2) != LUA_TTABLE) {
    lua_pop(L, 2);
    return 0;
  }
  lua_remove(L, -2);
  return 1;
}

/* replaces the value on top by value[key], found with raw lookups along __index tables, or nil */
static void lookup_field(lua_State *L, const char *key, size_t len) {
  for (int depth = 0; depth < LOOKUP_DEPTH; depth++) {
    if (lua_type(L, -1) == LUA_TTABLE) {
      lua_pushlstring(L, key, len);
      if (lua_rawget(L, -2) != LUA_TNIL) {
        lua_remove(L, -2);
        return;
      }
      lua_pop(L, 1);
    }
    if (!push_index_table(L, -1)) break;
    lua_remove(L, -2);
  }
  lua_pop(L, 1);
  lua_pushnil(L);
}

/* adds head..key -> (value is a table) to the set at index `set` for each identifier key of the table
   on top starting with prefix; methods keeps only functions */
static void add_keys(lua_State *L, int set, const char *head, const char *prefix, int methods) {
  size_t plen = strlen(prefix);
  lua_pushnil(L);
  while (lua_next(L, -2)) {
    size_t klen;
    int vtype = lua_type(L, -1);
    if (lua_type(L, -2) == LUA_TSTRING && (!methods || vtype == LUA_TFUNCTION)) {
      const char *key = lua_tolstring(L, -2, &klen);
      if (klen >= plen && memcmp(key, prefix, plen) == 0 && is_identifier(key, klen)) {
        lua_pushfstring(L, "%s%s", head, key);
        lua_pushboolean(L, vtype == LUA_TTABLE);
        lua_rawset(L, set);
      }
    }
    lua_pop(L, 1);
  }
}

/* adds the keys of the value on top and of its __index tables; pops the value */
static void add_keys_along_index(lua_State *L, int set, const char *head, const char *prefix,
                                 int methods) {
  for (int depth = 0; depth < LOOKUP_DEPTH; depth++) {
    if (lua_type(L, -1) == LUA_TTABLE) add_keys(L, set, head, prefix, methods);
    if (!push_index_table(L, -1)) break;
    lua_remove(L, -2);
  }
  lua_pop(L, 1);
}

static void add_keywords(lua_State *L, int set, const char *prefix) {
  size_t plen = strlen(prefix);
  for (int i = 0; keywords[i]; i++) {
    if (strncmp(keywords[i], prefix, plen) != 0) continue;
    lua_pushstring(L, keywords[i]);
    lua_pushboolean(L, 0);
    lua_rawset(L, set);
  }
}

/* protected: returns the set {candidate = is_table} completing the word `text` (lightuserdata 1),
   a chain name.name...[.:]prefix walked from the globals */
static int collect_candidates(lua_State *L) {
  const char *text = lua_touserdata(L, 1);
  const char *last = strrchr(text, '.'), *colon = strrchr(text, ':');
  if (colon && (!last || colon > last)) last = colon;
  lua_newtable(L);
  int set = lua_gettop(L);
  lua_pushglobaltable(L);
  if (last == NULL) {
    add_keys_along_index(L, set, "", text, 0);
    add_keywords(L, set, text);
    return 1;
  }
  for (const char *s = text; s < last;) {
    const char *e = s + strcspn(s, ".:");
    if (e > last) e = last;
    if (*e == ':' && e != last) return 1;  // ':' only before the method name
    if (!is_identifier(s, (size_t)(e - s))) return 1;
    lookup_field(L, s, (size_t)(e - s));
    s = e + 1;
  }
  lua_pushlstring(L, text, (size_t)(last - text) + 1);
  const char *head = lua_tostring(L, -1);
  lua_insert(L, -2);
  add_keys_along_index(L, set, head, last + 1, *last == ':');
  lua_settop(L, set);
  return 1;
}

/* longest common prefix of the n strings in v */
static size_t common_prefix(char **v, int n) {
  size_t len = strlen(v[0]);
  for (int i = 1; i < n; i++) {
    size_t k = 0;
    while (k < len && v[i][k] == v[0][k]) k++;
    len = k;
  }
  return len;
}

/* copies the n keys of the set on top into v[1..n]; returns 0 (freeing them) when out of memory */
static int copy_keys(lua_State *L, char **v, int n) {
  int i = 1, ok = 1;
  lua_pushnil(L);
  while (lua_next(L, -2)) {
    if (i <= n && (v[i++] = strdup(lua_tostring(L, -2))) == NULL) ok = 0;
    lua_pop(L, 1);
  }
  if (!ok) for (i = 1; i <= n; i++) free(v[i]);
  return ok;
}

/* turns the candidate set on top into readline's match list: [0] the text to insert (the common
   prefix), then the candidates, NULL-terminated; NULL when there is none */
static char **match_list(lua_State *L) {
  int n = 0, is_table = 0;
  lua_pushnil(L);
  while (lua_next(L, -2)) {
    n++;
    is_table = lua_toboolean(L, -1);
    lua_pop(L, 1);
  }
  char **v = n ? calloc((size_t)n + 2, sizeof(char *)) : NULL;
  if (v == NULL) return NULL;
  if (!copy_keys(L, v, n)) {
    free(v);
    return NULL;
  }
  if (n == 1) {  // a single match goes in [0] alone
    v[0] = v[1];
    v[1] = NULL;
    rl_completion_append_character = is_table ? '.' : '\0';
  } else {
    v[0] = strndup(v[1], common_prefix(v + 1, n));
    if (v[0] == NULL) {
      for (int i = 1; i <= n; i++) free(v[i]);
      free(v);
      return NULL;
    }
  }
  return v;
}

/*---------------------------------------------------------------- channel names inside strings */

static int is_name_char(char c) {
  return c == '_' || c == '.' || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
}

static int skip_space_back(const char *line, int i) {
  while (i >= 0 && (line[i] == ' ' || line[i] == '\t')) i--;
  return i;
}

/* the method name ending at line[i] after a ':' ; returns the index of the ':' or -1 */
static int method_colon(const char *line, int i, const char *const *methods) {
  int e = i;
  while (i >= 0 && is_name_char(line[i]) && line[i] != '.') i--;
  if (i < 0 || line[i] != ':') return -1;
  for (int k = 0; methods[k]; k++)
    if ((int)strlen(methods[k]) == e - i && strncmp(line + i + 1, methods[k], (size_t)(e - i)) == 0) return i;
  return -1;
}

/* pushes value.channel_names of the name chain (a.b.c) ending before line[colon], found from the
   globals by lookups only; returns 1 when it is a table, else pushes nothing */
static int push_names_of(lua_State *L, const char *line, int colon) {
  int b = colon - 1;
  while (b >= 0 && is_name_char(line[b])) b--;
  const char *s = line + b + 1, *end = line + colon;
  if (s == end) return 0;
  lua_pushglobaltable(L);
  while (s < end) {
    const char *e = s;
    while (e < end && *e != '.') e++;
    if (!is_identifier(s, (size_t)(e - s))) { lua_pop(L, 1); return 0; }
    lookup_field(L, s, (size_t)(e - s));
    s = e + 1;
  }
  lookup_field(L, "channel_names", strlen("channel_names"));
  if (lua_type(L, -1) == LUA_TTABLE) return 1;
  lua_pop(L, 1);
  return 0;
}

/* the channel names that complete a string opened at line[quote]: right after
   <obj>:get( / :unit( / :series( / :set{[, or in a "channels = {" list inside <obj>:record{...}
   or <obj>:run{...}; pushes obj.channel_names and returns 1, else pushes nothing */
static int push_channel_context(lua_State *L, const char *line, int quote) {
  static const char *const direct[] = { "get", "series", "set", NULL };
  static const char *const lists[] = { "record", "run", NULL };
  int i = skip_space_back(line, quote - 1);
  if (i >= 0 && line[i] == '[') i = skip_space_back(line, i - 1);   // set{["
  if (i >= 0 && (line[i] == '(' || line[i] == '{')) {
    int colon = method_colon(line, skip_space_back(line, i - 1), direct);
    if (colon >= 0) return push_names_of(L, line, colon);
  }
  for (int k = quote - 1; k >= 0; k--) {            // inside channels = { ..., "
    if (line[k] == '}') return 0;
    if (line[k] != '{') continue;
    int e = skip_space_back(line, k - 1);
    if (e < 0 || line[e] != '=') return 0;
    e = skip_space_back(line, e - 1);
    if (e < 7 || strncmp(line + e - 7, "channels", 8) != 0) return 0;
    for (int c = e - 8; c >= 0; c--) {
      if (line[c] != '{' && line[c] != '(') continue;
      int colon = method_colon(line, skip_space_back(line, c - 1), lists);
      if (colon >= 0) return push_names_of(L, line, colon);
    }
    return 0;
  }
  return 0;
}

/* protected: the set of channel names starting with `text` (lightuserdata 1) for the string opened
   at rl_line_buffer[quote] (integer 2); nil when the string is not a channel name */
static int collect_channels(lua_State *L) {
  const char *text = lua_touserdata(L, 1);
  int quote = (int)lua_tointeger(L, 2);
  if (!push_channel_context(L, rl_line_buffer, quote)) return 0;
  int names = lua_gettop(L);
  lua_newtable(L);
  size_t plen = strlen(text);
  for (lua_Integer i = 1; lua_rawgeti(L, names, i) == LUA_TSTRING; i++) {
    if (strncmp(lua_tostring(L, -1), text, plen) == 0) {
      lua_pushboolean(L, 0);
      lua_rawset(L, -3);
    } else {
      lua_pop(L, 1);
    }
  }
  lua_pop(L, 1);
  return 1;
}

/* channel names inside a string where one is expected; NULL lets readline complete file names */
static char **complete_in_string(lua_State *L, const char *text, int start) {
  int quote = start - 1;
  while (quote >= 0 && rl_line_buffer[quote] != rl_completion_quote_character) quote--;
  if (quote < 0 || !lua_checkstack(L, 8)) return NULL;
  int top = lua_gettop(L);
  char **matches = NULL;
  lua_pushcfunction(L, collect_channels);
  lua_pushlightuserdata(L, (void *)text);
  lua_pushinteger(L, quote);
  if (lua_pcall(L, 2, 1, 0) == LUA_OK && lua_type(L, -1) == LUA_TTABLE) {
    rl_attempted_completion_over = 1;   // a channel name: no file names here
    rl_completion_append_character = '\0';
    matches = match_list(L);
  }
  lua_settop(L, top);
  return matches;
}

/* readline's completion entry: Lua names outside strings; inside them channel names where a
   simulation expects one, else file names (readline's own completion, absolute paths too) */
static char **complete(const char *text, int start, int end) {
  (void)end;
  if (rl_completion_quote_character) return complete_in_string(completeL, text, start);
  rl_attempted_completion_over = 1;
  rl_completion_append_character = '\0';
  lua_State *L = completeL;
  if (!lua_checkstack(L, 4)) return NULL;
  int top = lua_gettop(L);
  char **matches = NULL;
  lua_pushcfunction(L, collect_candidates);
  lua_pushlightuserdata(L, (void *)text);
  if (lua_pcall(L, 1, 1, 0) == LUA_OK) matches = match_list(L);
  lua_settop(L, top);
  return matches;
}

static char lua_breaks[] = " \t\n\"\\'`@$><=;|&{([,+-*/%^~#}])";
static char string_breaks[] = " \t\n\"'";

/* the word break characters at the cursor: inside an unclosed string only blanks and quotes, so
   that a file name keeps its '/', '-' and '+' (readline skips a break character after the quote,
   which dropped the leading '/' of an absolute path) */
static char *word_breaks(void) {
  char open = 0;
  for (int i = 0; i < rl_point && rl_line_buffer[i]; i++) {
    char c = rl_line_buffer[i];
    if (open && c == '\\' && i + 1 < rl_point) i++;
    else if (open && c == open) open = 0;
    else if (!open && (c == '"' || c == '\'')) open = c;
  }
  return open ? string_breaks : lua_breaks;
}

static void setup_readline(lua_State *L) {
  completeL = L;
  rl_readline_name = "ferro";
  rl_catch_signals = 0;   // SIGINT and SIGWINCH are ours (on_prompt_signal)
  rl_catch_sigwinch = 0;
  rl_attempted_completion_function = complete;
  rl_basic_word_break_characters = lua_breaks;
  rl_completion_word_break_hook = word_breaks;
  rl_completer_quote_characters = "\"'";
  history_open();
}

/*---------------------------------------------------------------- statements (lua.c's logic) */

enum { STMT_EOF = -1, STMT_CANCEL = -2 };

/* the prompt: _PROMPT / _PROMPT2 when they are strings (as lua.c), else "> " / ">> " */
static const char *get_prompt(lua_State *L, int firstline) {
  const char *p = firstline ? "> " : ">> ";
  if (lua_getglobal(L, firstline ? "_PROMPT" : "_PROMPT2") == LUA_TSTRING) p = lua_tostring(L, -1);
  return p;  // the string stays on the stack until push_line pops it
}

/* reads a line and pushes it (a first line "=e" becomes e, tried as an expression first); returns a
   LINE_ status */
static int push_line(lua_State *L, int firstline) {
  char *line;
  int status = prompt_read(get_prompt(L, firstline), &line);
  lua_pop(L, 1);
  if (status != LINE_OK) return status;
  if (firstline && line[0] == '=') lua_pushstring(L, line + 1);   // "=e": the expression e
  else lua_pushstring(L, line);
  free(line);
  return LINE_OK;
}

/* true if the load status on top is a syntax error at the end of the input */
static int is_incomplete(lua_State *L, int status) {
  static const char mark[] = "<eof>";
  size_t len;
  if (status != LUA_ERRSYNTAX) return 0;
  const char *msg = lua_tolstring(L, -1, &len);
  return len >= sizeof(mark) - 1 && strcmp(msg + len - (sizeof(mark) - 1), mark) == 0;
}

/* loads "return <line>" so that expressions print; on success pushes the chunk. The values pass
   through an identity function so that a call on the line is not a tail call: its frame stays on
   the stack and an error inside it names the line (stdin:1), not the library function it called */
static int add_return(lua_State *L, int line) {
  const char *text = lua_tostring(L, line);
  const char *ret = lua_pushfstring(L, "return (function(...) return ... end)(%s\n)", text);
  int status = luaL_loadbuffer(L, ret, strlen(ret), "=stdin");
  if (status == LUA_OK) {
    lua_remove(L, -2);
    history_add(text);
  } else {
    lua_pop(L, 2);
  }
  return status;
}

/* loads the text at `line` as a statement, reading more lines while it is incomplete; pushes the
   chunk or the error message, or nothing for STMT_CANCEL */
static int load_statement(lua_State *L, int line) {
  for (;;) {
    size_t len;
    const char *text = lua_tolstring(L, line, &len);
    int status = luaL_loadbuffer(L, text, len, "=stdin");
    if (!is_incomplete(L, status)) {
      history_add(text);
      return status;
    }
    int more = push_line(L, 0);
    if (more == LINE_CANCEL) {
      lua_pop(L, 1);
      return STMT_CANCEL;
    }
    if (more == LINE_EOF) {  // end of input inside a statement: report it on a line of its own
      fputc('\n', stdout);
      history_add(text);
      return status;
    }
    lua_remove(L, -2);  // the syntax error
    lua_pushliteral(L, "\n");
    lua_insert(L, -2);
    lua_concat(L, 3);
  }
}

/* reads one statement: pushes its chunk (LUA_OK) or an error message, or nothing (STMT_ status) */
static int read_statement(lua_State *L) {
  int status = push_line(L, 1);
  if (status == LINE_EOF) return STMT_EOF;
  if (status == LINE_CANCEL) return STMT_CANCEL;
  int line = lua_gettop(L);
  status = add_return(L, line);
  if (status != LUA_OK) status = load_statement(L, line);
  lua_remove(L, line);
  return status;
}

/*---------------------------------------------------------------- printing results */

static const char pretty_key = 'p';  // registry[&pretty_key]: the ferro.pretty printer, if loaded

static void load_pretty(lua_State *L) {
  lua_getglobal(L, "require");
  lua_pushliteral(L, "ferro.pretty");
  if (lua_pcall(L, 1, 1, 0) != LUA_OK || lua_isnil(L, -1)) {
    lua_pop(L, 1);
    lua_pushnil(L);
  }
  lua_rawsetp(L, LUA_REGISTRYINDEX, &pretty_key);
}

/* pushes the readable form of the value at idx */
static void push_readable(lua_State *L, int idx) {
  if (lua_rawgetp(L, LUA_REGISTRYINDEX, &pretty_key) == LUA_TNIL) {
    lua_pop(L, 1);
    luaL_tolstring(L, idx, NULL);
    return;
  }
  lua_pushvalue(L, idx);
  lua_call(L, 1, 1);
  if (lua_type(L, -1) != LUA_TSTRING) {
    luaL_tolstring(L, -1, NULL);
    lua_remove(L, -2);
  }
}

/* protected: returns the readable forms of all its arguments, separated by tabs */
static int format_results(lua_State *L) {
  int n = lua_gettop(L);
  luaL_checkstack(L, 4, "too many results to print");
  lua_pushliteral(L, "");
  for (int i = 1; i <= n; i++) {
    if (i > 1) lua_pushliteral(L, "\t");
    push_readable(L, i);
    lua_concat(L, lua_gettop(L) - n);
  }
  return 1;
}

/* prints the values from index first to the top, and pops them */
static void print_results(lua_State *L, int first) {
  int n = lua_gettop(L) - first + 1;
  if (n <= 0) return;
  lua_pushcfunction(L, format_results);
  lua_insert(L, first);
  int status = fe_replDocall(L, n, 1);
  if (status == LUA_OK) {
    size_t len;
    const char *s = lua_tolstring(L, -1, &len);
    fwrite(s, 1, len, stdout);
    fputc('\n', stdout);
    fflush(stdout);
    lua_pop(L, 1);
  } else {
    fe_replReport(L, "error printing the result", status);
  }
}

/*---------------------------------------------------------------- the loop */

/* handlers kept for the whole session; docall swaps SIGINT's while a chunk runs */
static void install_prompt_signals(struct sigaction *old_int, struct sigaction *old_winch) {
  struct sigaction act;
  memset(&act, 0, sizeof(act));
  act.sa_handler = on_prompt_signal;
  sigemptyset(&act.sa_mask);
  sigaction(SIGINT, &act, old_int);
  sigaction(SIGWINCH, &act, old_winch);
}

void fe_replRun(lua_State *L) {
  struct sigaction old_int, old_winch;
  setup_readline(L);
  load_pretty(L);
  install_prompt_signals(&old_int, &old_winch);
  for (;;) {
    int status = read_statement(L);
    if (status == STMT_EOF) break;
    if (status == STMT_CANCEL) continue;
    int base = lua_gettop(L);
    if (status == LUA_OK) status = fe_replDocall(L, 0, LUA_MULTRET);
    if (status == LUA_OK) print_results(L, base);
    else fe_replReport(L, NULL, status);
    lua_settop(L, base - 1);
  }
  fputc('\n', stdout);
  fflush(stdout);
  history_save();
  sigaction(SIGINT, &old_int, NULL);
  sigaction(SIGWINCH, &old_winch, NULL);
  completeL = NULL;
}
