// Shared-memory files of Fast DDS processes that no longer run (no DDS needed to find them:
// the services call it before their participant exists, tests and the run fixture after their
// processes are gone).
#pragma once

#include <string>

namespace heliflex {

// Removes what Fast DDS processes that no longer run left in `dir` (killed processes leave
// their segments, port rings and semaphores, fastdds-notes.md pitfall 6): files of this user
// named fastrtps_*, sem.fastrtps_* or fast_datasharing_*, at least min_age_s old, that no
// process maps and, for a segment and its <segment>_el lock file, whose lock no process holds
// (Fast DDS takes it before it makes the segment). Files of live processes (other runs, other
// domains) are never touched. Returns how many were removed.
int remove_stale_shm_files(const std::string& dir = "/dev/shm", double min_age_s = 10.0);

}  // namespace heliflex
