// peak_rss CMD [ARGS...]: runs CMD and prints its peak resident memory in KiB on stderr as
// "peak_rss_kib N". Linux keeps a process's high-water mark across exec, so a child forked
// from a large process (a Python script) would report the parent's size; this helper is small
// (libc only), so what it prints is CMD's own peak to within the helper's few hundred KiB.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fputs("usage: peak_rss CMD [ARGS...]\n", stderr);
    return 2;
  }
  const pid_t pid = fork();
  if (pid == 0) {
    execvp(argv[1], argv + 1);
    std::perror("peak_rss: exec");
    _exit(127);
  }
  int status = 0;
  struct rusage usage {};
  if (pid < 0 || wait4(pid, &status, 0, &usage) < 0) {
    std::perror("peak_rss");
    return 2;
  }
  std::fprintf(stderr, "peak_rss_kib %ld\n", usage.ru_maxrss);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}
