// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmOutputFiles.h
 * @brief A run's output files, made visible together or not at all.
 *
 * Every file is first written under a temporary name in its own folder (".NAME.part-PID.EXT",
 * so it never looks like an output) and renamed into place by Commit, the files marked `last` (a
 * .vtm collection) after all others: a reader never finds a collection whose pieces are
 * missing or short. A set destroyed without a successful Commit removes its temporary files
 * and the folders it created (when left empty); files that existed before are never touched
 * until Commit replaces them.
 *
 * Failures are one line; a full file system reads "no space left on device while writing
 * 'FILE'".
 */
#ifndef mmOutputFiles_h
#define mmOutputFiles_h

#include "MultiMaterialFiltersModule.h" // For export macro

#include <mutex>  // For std::mutex
#include <string> // For std::string
#include <vector> // For std::vector

class MULTIMATERIALFILTERS_EXPORT mmOutputFiles
{
public:
  mmOutputFiles() = default;
  ~mmOutputFiles();
  mmOutputFiles(const mmOutputFiles&) = delete;
  mmOutputFiles& operator=(const mmOutputFiles&) = delete;

  /// Register `file`; returns the temporary name to write it under (the same name again for a
  /// file staged already: writing it again replaces its staged bytes). Thread-safe.
  std::string Stage(const std::string& file, bool last = false);

  /**
   * Stage `file` and write `bytes` to its temporary name, every write and the close checked.
   * Returns false with a one-line reason (mmWriteFailure). Thread-safe.
   */
  bool Write(
    const std::string& file, const std::string& bytes, std::string& error, bool last = false);

  /// `folder` was created for these files: Abort removes it when it is empty.
  void AddCreatedFolder(const std::string& folder);

  /**
   * Rename every staged file into place (the `last` ones at the end). A target that is a folder
   * is refused before the first rename; a rename that fails after others (a disk removed
   * meanwhile) leaves those in place. False with a reason.
   */
  bool Commit(std::string& error);

  /// Remove the temporary files and the created folders left empty. Called by the destructor
  /// unless Commit succeeded.
  void Abort();

  /// Number of files staged so far.
  std::size_t GetNumberOfFiles() const { return this->Files.size(); }

private:
  struct Entry
  {
    std::string File;
    std::string Temporary;
    bool Last = false;
  };
  std::vector<Entry> Files;
  std::vector<std::string> Folders;
  std::mutex Mutex;
  bool Committed = false;
};

/**
 * The one-line reason a write of `file` failed: "no space left on device while writing 'FILE'"
 * when `err` is ENOSPC or EDQUOT, or when `err` is 0 (unknown, a VTK writer) and the file
 * system of `file` has no block left; "cannot write 'FILE': REASON" otherwise.
 */
MULTIMATERIALFILTERS_EXPORT std::string mmWriteFailure(const std::string& file, int err = 0);

/**
 * True when the file system holding `file` has no block left for this process (free blocks
 * for root, available blocks otherwise). A write that ran out of space leaves it so.
 */
MULTIMATERIALFILTERS_EXPORT bool mmFileSystemFull(const std::string& file);

#endif
