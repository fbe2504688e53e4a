// SPDX-License-Identifier: BSD-3-Clause
#include "mmOutputFiles.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

namespace
{
std::string Folder(const std::string& file)
{
  const std::size_t slash = file.rfind('/');
  return slash == std::string::npos ? std::string(".") : file.substr(0, slash == 0 ? 1 : slash);
}

std::string BaseName(const std::string& file)
{
  const std::size_t slash = file.rfind('/');
  return slash == std::string::npos ? file : file.substr(slash + 1);
}
} // namespace

bool mmFileSystemFull(const std::string& file)
{
  struct statvfs fs;
  if (statvfs(Folder(file).c_str(), &fs) != 0)
    return false;
  // ramfs and an unlimited tmpfs report no blocks at all: never full.
  return fs.f_blocks > 0 && (geteuid() == 0 ? fs.f_bfree : fs.f_bavail) == 0;
}

std::string mmWriteFailure(const std::string& file, int err)
{
  const bool full = err == ENOSPC || err == EDQUOT || (err == 0 && mmFileSystemFull(file));
  if (full)
    return "no space left on device while writing '" + file + "'";
  return "cannot write '" + file + "'" + (err ? std::string(": ") + std::strerror(err) : "");
}

mmOutputFiles::~mmOutputFiles()
{
  if (!this->Committed)
    this->Abort();
}

std::string mmOutputFiles::Stage(const std::string& file, bool last)
{
  Entry e;
  e.File = file;
  const std::string folder = Folder(file);
  // ".NAME.part-PID.EXT": hidden, and the extensions kept, since some writers choose by them
  // (NIfTI's .nii.gz) or append theirs (PLY).
  const std::string base = BaseName(file);
  const std::size_t dot = base.find('.', 1);
  const std::string stem = dot == std::string::npos ? base : base.substr(0, dot);
  const std::string ext = dot == std::string::npos ? std::string() : base.substr(dot);
  e.Temporary = (file.find('/') == std::string::npos ? std::string() : folder + "/") + "." + stem +
    ".part-" + std::to_string(static_cast<long>(getpid())) + ext;
  e.Last = last;
  std::lock_guard<std::mutex> lock(this->Mutex);
  for (Entry& staged : this->Files)
    if (staged.File == file)
    {
      // Staged already (a file written, then rewritten: an OBJ given its materials).
      staged.Last = staged.Last || last;
      return staged.Temporary;
    }
  this->Files.push_back(e);
  return e.Temporary;
}

bool mmOutputFiles::Write(
  const std::string& file, const std::string& bytes, std::string& error, bool last)
{
  const std::string temporary = this->Stage(file, last);
  const int fd = open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0)
  {
    error = mmWriteFailure(file, errno);
    return false;
  }
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0)
  {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0)
    {
      const int err = n < 0 ? errno : ENOSPC;
      close(fd);
      error = mmWriteFailure(file, err);
      return false;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (close(fd) != 0)
  {
    error = mmWriteFailure(file, errno);
    return false;
  }
  return true;
}

void mmOutputFiles::AddCreatedFolder(const std::string& folder)
{
  std::lock_guard<std::mutex> lock(this->Mutex);
  this->Folders.push_back(folder);
}

bool mmOutputFiles::Commit(std::string& error)
{
  // What would make a rename fail, checked before the first one: a target that is a folder.
  for (const Entry& e : this->Files)
  {
    struct stat st;
    if (stat(e.File.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    {
      error = "cannot write '" + e.File + "': it is a directory";
      return false;
    }
  }
  for (const bool last : { false, true })
    for (const Entry& e : this->Files)
      if (e.Last == last && std::rename(e.Temporary.c_str(), e.File.c_str()) != 0)
      {
        error = "cannot rename '" + e.Temporary + "' to '" + e.File + "': " + std::strerror(errno);
        return false;
      }
  this->Committed = true;
  return true;
}

void mmOutputFiles::Abort()
{
  for (const Entry& e : this->Files)
    unlink(e.Temporary.c_str()); // absent when never written or already renamed
  for (auto f = this->Folders.rbegin(); f != this->Folders.rend(); ++f)
    rmdir(f->c_str()); // only succeeds when empty
  this->Files.clear();
  this->Folders.clear();
}
