# What one input publisher says it wrote, 1 Hz and once at the end (end_of_stream true).
# Topic /auvgrav/source_status (reliable, transient local, depth 1 per writer).
# Same fields as io/dds/idl/SourceStatus.idl.
int64 t_ns                 # UTC, ns since 1970-01-01, when the status was formed
uint64 source_id           # FNV-1a 64 of the writing participant's GUID prefix
string<=64 source_name     # the participant's name
bool end_of_stream         # the publisher's last status
bool has_triax             # this participant writes /auvgrav/triax
bool has_nav               # this participant writes /auvgrav/nav
int64 triax_written        # triax samples accepted by DDS so far
int64 triax_unmatched      # of them, written while no reader was matched
int64 triax_failed         # publish() refused (back-pressure timeout)
uint32 triax_last_seq      # seq of the last triax sample written
int64 triax_last_t_ns      # its t_ns
int64 nav_written
int64 nav_unmatched
int64 nav_failed
int64 nav_last_t_ns        # t_ns of the last nav sample written
