/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Description
    The only door between the fluid solver and LIGGGHTS.

    A plain C++ header on purpose: LIGGGHTS' own headers clash with
    OpenFOAM's (class Pair, <error.h>, <memory.h>), so every LIGGGHTS call
    lives in liggghtsBridge.C and nothing of OpenFOAM is included there.

    Each rank reads and writes only the atoms LIGGGHTS holds on it (its
    nlocal atoms, in LIGGGHTS' own order): no per-tag array of all beads is
    built, gathered or summed over ranks. The global per-tag blocks of
    library_cfd_coupling.h stay for the few properties read whole.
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
    //- The step count a resumed script asks for (its variable
    //  stirtank_reset_step), -1 if none: LIGGGHTS takes a restart's
    //  reset_timestep only right before a run, and this solver defines fixes
    //  after the script, so the first run issues it
    long pendingStep_;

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

    //- The DEM step LIGGGHTS is at (a pending reset's, before the first run)
    long step() const;

    //- Remove a fix. Why not command("unfix ..."): a "run ... pre no" keeps
    //  the fix lists LIGGGHTS built at its last set-up, and after an unfix
    //  they point at the wrong fixes (the particles stop moving); the next
    //  run sets up again
    void unfix(const std::string& id);

    //- Largest particle tag (all ranks)
    int maxTag() const;

    //- DEM time step as set in the script
    double timestep() const;

    //- Number of particles LIGGGHTS holds (all ranks)
    double nParticles() const;

    // The atoms this rank holds (index 0 .. nLocal()-1, LIGGGHTS' order,
    // valid until the next run)

        int nLocal() const;
        const int* tags() const;
        double* const* x() const;
        double* const* v() const;
        const double* radius() const;
        double* const* omega() const;

        //- Define a per-atom vector property of width values: a fix
        //  property/atom that LIGGGHTS carries with each atom from rank to
        //  rank, 0 for a new atom, not written to restart files. Why: state
        //  a bead needs at the next coupling step follows the bead,
        //  whichever rank holds it then
        void defineAtomProperty(const std::string& id, int width);

        //- Its values for this rank's atoms
        double* const* atomProperty(const std::string& id) const;

        //- Hand the fluid's force for the next coupling step to this rank's
        //  atoms: drag 3 per atom (the explicit dragforce), and for the
        //  implicit variant K 1 and uf 3 per atom (else null), in LIGGGHTS'
        //  order; and put it into the forces the next step's first half
        //  kick reads. Why: those forces were summed in the last step with
        //  the old fluid force, while a set-up (a resume, an insertion
        //  batch) sums them anew with the new one; without this the two
        //  differ by dt/2 dF/m, and a resumed run is not the uninterrupted
        //  one. The drag is then also held exactly constant over the
        //  coupling interval.
        void pushLocalFluidForce
        (
            const double* drag,
            const double* K,
            const double* uf
        ) const;

        //- The rotational drag torque, 3 per atom in LIGGGHTS' order
        void pushLocalTorque(const double* torque) const;
};

} // namespace stirtank

#endif
