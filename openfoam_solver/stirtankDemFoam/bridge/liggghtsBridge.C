/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "liggghtsBridge.H"

#include "lammps.h"
#include "library.h"
#include "library_cfd_coupling.h"
#include "atom.h"
#include "update.h"
#include "modify.h"
#include "fix.h"
#include "force.h"
#include "input.h"
#include "variable.h"

#include <vector>

namespace stirtank
{

LiggghtsBridge::LiggghtsBridge
(
    MPI_Comm comm,
    const std::string& script,
    const std::string& logFile
)
:
    lmp_(nullptr),
    setupNext_(true),
    pendingStep_(-1)
{
    // "-screen none" crashes insert/pack on rank 0: send the screen to a file
    std::vector<std::string> args =
        {"liggghts", "-log", logFile, "-screen", logFile + ".screen"};
    std::vector<char*> argv;
    for (std::string& a : args)
    {
        argv.push_back(&a[0]);
    }
    lammps_open(int(argv.size()), argv.data(), comm, &lmp_);
    lammps_file(lmp_, script.c_str());

    LAMMPS_NS::Variable& vars =
        *static_cast<LAMMPS_NS::LAMMPS*>(lmp_)->input->variable;
    char name[] = "stirtank_reset_step";
    if (vars.find(name) >= 0)
    {
        pendingStep_ = std::stol(vars.retrieve(name));
    }
}


LiggghtsBridge::~LiggghtsBridge()
{
    if (lmp_)
    {
        lammps_close(lmp_);
        lmp_ = nullptr;
    }
}


void LiggghtsBridge::command(const std::string& cmd)
{
    lammps_command(lmp_, cmd.c_str());
}


void LiggghtsBridge::run(int nSteps)
{
    if (pendingStep_ >= 0)
    {
        command("reset_timestep " + std::to_string(pendingStep_));
        pendingStep_ = -1;
        setupNext_ = true;
    }
    std::string cmd = "run " + std::to_string(nSteps);
    if (!setupNext_)
    {
        cmd += " pre no post no";
    }
    setupNext_ = false;
    lammps_command(lmp_, cmd.c_str());
}


void LiggghtsBridge::define(const std::string& cmd)
{
    command(cmd);
    setUpNextRun();
}


long LiggghtsBridge::step() const
{
    if (pendingStep_ >= 0)
    {
        return pendingStep_;
    }
    return long(static_cast<LAMMPS_NS::LAMMPS*>(lmp_)->update->ntimestep);
}


void LiggghtsBridge::unfix(const std::string& id)
{
    command("unfix " + id);
    setupNext_ = true;
}


int LiggghtsBridge::maxTag() const
{
    return liggghts_get_maxtag(lmp_);
}


double LiggghtsBridge::timestep() const
{
    return static_cast<LAMMPS_NS::LAMMPS*>(lmp_)->update->dt;
}


double LiggghtsBridge::nParticles() const
{
    return static_cast<LAMMPS_NS::LAMMPS*>(lmp_)->atom->natoms;
}


int LiggghtsBridge::nLocal() const
{
    return static_cast<LAMMPS_NS::LAMMPS*>(lmp_)->atom->nlocal;
}


const int* LiggghtsBridge::tags() const
{
    return static_cast<LAMMPS_NS::LAMMPS*>(lmp_)->atom->tag;
}


double* const* LiggghtsBridge::x() const
{
    return static_cast<LAMMPS_NS::LAMMPS*>(lmp_)->atom->x;
}


double* const* LiggghtsBridge::v() const
{
    return static_cast<LAMMPS_NS::LAMMPS*>(lmp_)->atom->v;
}


const double* LiggghtsBridge::radius() const
{
    return static_cast<LAMMPS_NS::LAMMPS*>(lmp_)->atom->radius;
}


double* const* LiggghtsBridge::omega() const
{
    return static_cast<LAMMPS_NS::LAMMPS*>(lmp_)->atom->omega;
}


void LiggghtsBridge::defineAtomProperty(const std::string& id, const int width)
{
    std::string cmd = "fix " + id + " all property/atom " + id + " vector no no no";
    for (int k = 0; k < width; ++k)
    {
        cmd += " 0";
    }
    define(cmd);
}


double* const* LiggghtsBridge::atomProperty(const std::string& id) const
{
    LAMMPS_NS::Modify& modify = *static_cast<LAMMPS_NS::LAMMPS*>(lmp_)->modify;
    return modify.fix[modify.find_fix(id.c_str())]->array_atom;
}


namespace
{

LAMMPS_NS::Fix* fixNamed(LAMMPS_NS::Modify& modify, const char* id)
{
    const int i = modify.find_fix(id);
    return i < 0 ? nullptr : modify.fix[i];
}

} // namespace


void LiggghtsBridge::pushLocalFluidForce
(
    const double* drag,
    const double* K,
    const double* uf
) const
{
    auto* lmp = static_cast<LAMMPS_NS::LAMMPS*>(lmp_);
    LAMMPS_NS::Modify& modify = *lmp->modify;
    LAMMPS_NS::Atom& atom = *lmp->atom;
    const bool implicit = K && uf;
    LAMMPS_NS::Fix* fDrag = fixNamed(modify, "dragforce");
    LAMMPS_NS::Fix* fK = implicit ? fixNamed(modify, "Ksl") : nullptr;
    LAMMPS_NS::Fix* fU = implicit ? fixNamed(modify, "uf") : nullptr;
    // what couple/cfd/force adds to f in post_force at particle velocity v:
    // the explicit dragforce, plus Ksl (uf - v) for the implicit variant
    const auto fluidForce = [&](int i, int d, double vel)
    {
        double f = fDrag->array_atom[i][d];
        if (implicit)
        {
            f += fK->vector_atom[i]*(fU->array_atom[i][d] - vel);
        }
        return f;
    };
    const int n = atom.nlocal;
    // the last post_force saw the half-step velocity, v - dt/2 f/m now; a
    // set-up would add the new force at the full-step velocity
    const double halfDt = 0.5*lmp->update->dt*lmp->force->ftm2v;
    for (int i = 0; i < n; ++i)
    {
        double old[3];
        for (int d = 0; d < 3; ++d)
        {
            old[d] =
                fluidForce(i, d, atom.v[i][d] - halfDt*atom.f[i][d]/atom.rmass[i]);
        }
        for (int d = 0; d < 3; ++d)
        {
            fDrag->array_atom[i][d] = drag[3*i + d];
            if (implicit)
            {
                fU->array_atom[i][d] = uf[3*i + d];
            }
        }
        if (implicit)
        {
            fK->vector_atom[i] = K[i];
        }
        for (int d = 0; d < 3; ++d)
        {
            atom.f[i][d] += fluidForce(i, d, atom.v[i][d]) - old[d];
        }
    }
}


void LiggghtsBridge::pushLocalTorque(const double* torque) const
{
    auto* lmp = static_cast<LAMMPS_NS::LAMMPS*>(lmp_);
    LAMMPS_NS::Fix* fT = fixNamed(*lmp->modify, "hdtorque");
    const int n = lmp->atom->nlocal;
    for (int i = 0; i < n; ++i)
    {
        for (int d = 0; d < 3; ++d)
        {
            fT->array_atom[i][d] = torque[3*i + d];
        }
    }
}

} // namespace stirtank
