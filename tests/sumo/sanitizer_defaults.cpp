// Sanitizer settings for the real-SUMO tests, compiled into the test binaries (inert without
// sanitizers): LeakSanitizer reads these hooks at start-up, before the environment's options.
//  - SUMO's XML stack (xerces-c, ICU) keeps allocations for the life of the process, also
//    after libsumo::Simulation::close(): not leaks of ours.
extern "C" __attribute__((visibility("default"), used)) const char* __lsan_default_suppressions() {
  return "leak:libxerces-c\n"
         "leak:libicuuc\n";
}
#ifdef V2VLP_FASTDDS_ASAN_WORKAROUND
// - Debian's Fast DDS 2.9 deletes an RTPSWriter member through a base of another size when a
//   DataWriter is deleted (AddressSanitizer: new-delete-type-mismatch in
//   RTPSWriter::~RTPSWriter, with the shipped profiles too): inside libfastrtps, not ours.
extern "C" __attribute__((visibility("default"), used)) const char* __asan_default_options() {
  return "new_delete_type_mismatch=0";
}
#endif
