# CLEARRIG_SANITIZE: AddressSanitizer + UndefinedBehaviorSanitizer over the whole build
# (README "Tests"; docs/ci.md "Sanitizers"). CLEARRIG_TSAN: ThreadSanitizer over the whole build.
if(CLEARRIG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 under -fsanitize reports -Wmaybe-uninitialized inside libstdc++'s <regex>
    # (clearance/campaign/user_model_parse.cc), which -Werror turned into a failed build.
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  # libfastrtps 2.9 (not ours, not instrumented) deletes RTPSWriter through a base pointer of
  # another size: 22 new-delete-type-mismatch reports per DDS test. Everything else halts.
  set(CLEARRIG_ASAN_OPTIONS "ASAN_OPTIONS=new_delete_type_mismatch=0:halt_on_error=1:detect_leaks=0")
endif()
if(CLEARRIG_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
