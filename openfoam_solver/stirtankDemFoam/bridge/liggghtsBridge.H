/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Description
    The only door between the fluid solver and LIGGGHTS.

    A plain C++ header on purpose: LIGGGHTS' own headers clash with
    OpenFOAM's (class Pair, <error.h>, <memory.h>), so every LIGGGHTS call
    lives in liggghtsBridge.C and nothing of OpenFOAM is included there.

    Exchange arrays are LIGGGHTS' global per-tag blocks: shape
    [maxTag][width], contiguous, viewed as double**. Pulls fill them on every
    rank; pushes are summed over ranks, so each rank writes only the
    particles it owns and zeros elsewhere.
\*---------------------------------------------------------------------------*/

#ifndef liggghtsBridge_H
#define liggghtsBridge_H

#include <mpi.h>
#include <string>

namespace stirtank
{

class LiggghtsBridge
{
    void* lmp_;
    //- The next run sets up (pre yes): the first, and the first after a fix
    //  was removed
    bool setupNext_;

public:

    //- Start LIGGGHTS on comm, log to logFile, and read the input script
    LiggghtsBridge
    (
        MPI_Comm comm,
        const std::string& script,
        const std::string& logFile
    );

    ~LiggghtsBridge();

    LiggghtsBridge(const LiggghtsBridge&) = delete;
    LiggghtsBridge& operator=(const LiggghtsBridge&) = delete;

    //- Run one LIGGGHTS command
    void command(const std::string& cmd);

    //- Advance the DEM by nSteps (set-up on the first call and after unfix)
    void run(int nSteps);

    //- Define a fix (or any command that changes LIGGGHTS' set-up): the
    //  next run sets up again, as after unfix
    void define(const std::string& cmd);

    //- Make the next run set LIGGGHTS up again
    void setUpNextRun() { setupNext_ = true; }

    //- The DEM step LIGGGHTS is at
    long step() const;

    //- Remove a fix. Why not command("unfix ..."): a "run ... pre no" keeps
    //  the fix lists LIGGGHTS built at its last set-up, and after an unfix
    //  they point at the wrong fixes (the particles stop moving); the next
    //  run sets up again
    void unfix(const std::string& id);

    //- Largest particle tag (the length of every exchange array)
    int maxTag() const;

    //- DEM time step as set in the script
    double timestep() const;

    //- Number of particles LIGGGHTS holds (all ranks)
    double nParticles() const;

    //- (Re)allocate a [maxTag][width] exchange array, filled with init
    void allocate(double**& data, int width, double init) const;

    //- Release an array made by allocate
    static void release(double**& data);

    //- Fill data (every rank) with a per-particle property
    void pull(const char* name, const char* type, double**& data) const;

    //- Hand a per-particle property to LIGGGHTS (summed over ranks)
    void push(const char* name, const char* type, double** data) const;

    //- Hand the fluid's force for the next coupling step to LIGGGHTS (the
    //  explicit dragforce; Ksl and uf too for the implicit variant, else
    //  null) and put it into the forces the next step's first half kick
    //  reads. Why: those forces were summed in the last step with the old
    //  fluid force, while a set-up (a resume, an insertion batch) sums them
    //  anew with the new one; without this the two differ by dt/2 dF/m, and
    //  a resumed run is not the uninterrupted one. The drag is then also
    //  held exactly constant over the coupling interval.
    void pushFluidForce(double** drag, double** Ksl, double** uf) const;
};

} // namespace stirtank

#endif
