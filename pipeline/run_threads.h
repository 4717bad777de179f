// How many threads one survey run's stages may use at once: the machine's cores, or fewer when
// trackride run processes several survey runs at once (so that the total stays near --jobs).
#pragma once

namespace trackride::pipeline {

unsigned StageThreads();            // at least 1
void SetStageThreads(unsigned n);   // 0: the machine's cores again

}  // namespace trackride::pipeline
